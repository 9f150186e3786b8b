#include "stiction/cli/suite.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "stiction/cli/figures.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/cli/scenario_run.h"
#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/identification/tune.h"

namespace stiction::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFigureFile = "figure4.png";
constexpr const char* kFigureScript = "figure4.gp";

// ---- progress --------------------------------------------------------------------

// Estimates the time left: in-process lanes at the simulation rate measured so
// far (CSV writing included), DDS runs at their own pace.
class Progress {
 public:
  explicit Progress(const std::vector<SuiteScenario>& plan) {
    for (const SuiteScenario& s : plan) {
      if (s.transport == Transport::kInProcess) {
        inproc_s_ += s.scenario.duration_s * static_cast<double>(s.scenario.lanes.size());
      } else {
        dds_wall_s_ += DdsWall(s);
      }
    }
  }
  /// One in-process lane of `simulated_s` took `wall_s`.
  void LaneDone(double simulated_s, double wall_s) {
    inproc_s_ = std::max(0.0, inproc_s_ - simulated_s);
    simulated_s_ += simulated_s;
    wall_s_ += wall_s;
    if (wall_s_ > 0.0) rate_ = simulated_s_ / wall_s_;
  }
  void DdsDone(const SuiteScenario& s) { dds_wall_s_ = std::max(0.0, dds_wall_s_ - DdsWall(s)); }
  double remaining_s() const { return inproc_s_ / rate_ + dds_wall_s_; }

 private:
  static double DdsWall(const SuiteScenario& s) {
    const double start_stop_s = 5.0;  // processes, discovery, teardown
    if (s.transport == Transport::kDdsRealtime) return s.scenario.duration_s + start_stop_s;
    return s.scenario.duration_s * static_cast<double>(s.scenario.lanes.size()) / 50.0 +
           start_stop_s;
  }
  double rate_{400.0};  // simulated s per wall s: a first guess until measured
  double simulated_s_{0.0};
  double wall_s_{0.0};
  double inproc_s_{0.0};
  double dds_wall_s_{0.0};
};

std::string Seconds(double s) {
  if (s < 1.0) return "< 1 s";
  if (s < 120.0) return std::to_string(static_cast<int>(std::lround(s))) + " s";
  return std::to_string(static_cast<int>(std::lround(s / 60.0))) + " min";
}

// The scenario as it runs: `s.scenario` plus, for each lane of s.tune, that
// lane tuned by stiction tune's search (defaults: peak error, torque <= 1.5x
// pd's, gain margin >= 2) on the same joint but another noise realisation
// (seed + 1) than the one compared, added as "tuned-<lane>" and written to
// `dir`/tuned-<lane>.yaml. A search that finds no feasible point leaves the
// lane out, said so in `skipped`.
core::ScenarioParams WithTunedLanes(const SuiteScenario& s, const std::string& dir,
                                    std::vector<SkippedLane>& skipped, spdlog::logger& log) {
  core::ScenarioParams scenario = s.scenario;
  for (const std::string& name : s.tune) {
    identification::TuneOptions options;
    options.seed = s.scenario.seed + 1;
    const auto start = std::chrono::steady_clock::now();
    identification::TuneResult tuned;
    try {
      tuned = identification::TuneLane(s.scenario, name, options);
    } catch (const std::runtime_error& e) {
      skipped.push_back(
          {"tuned-" + name, std::string("tuning found no feasible point: ") + e.what()});
      log.warn("{}: lane 'tuned-{}' left out: {}", s.name, name, e.what());
      continue;
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto lane = std::find_if(scenario.lanes.begin(), scenario.lanes.end(),
                                   [&](const core::LaneSpec& l) { return l.name == name; });
    core::LaneSpec spec = *lane;
    spec.name = "tuned-" + name;
    spec.compensator = tuned.tuned;
    spec.compensator_file = dir + "/" + spec.name + ".yaml";
    WriteFileAtomically(spec.compensator_file,
                        "# Lane '" + name + "' of " + s.file +
                            " tuned by `stiction compare --suite` (stiction tune's search, "
                            "defaults, seed " +
                            std::to_string(options.seed) + "): " + tuned.stop_reason + "\n" +
                            config::CompensatorYaml(tuned.tuned, dir));
    log.info("suite {}: tuned lane '{}': {} simulations in {:.1f} s, peak {} rad (as shipped {})",
             s.name, name, tuned.simulations, wall_s, FormatScientific(tuned.best.objective_rad),
             FormatScientific(tuned.shipped.objective_rad));
    scenario.lanes.push_back(spec);
  }
  return scenario;
}

}  // namespace

SuiteResult RunSuite(const SuiteOptions& options, spdlog::logger& log) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<SuiteScenario> plan = PlanSuite(options);  // nothing written before this

  SuiteResult result;
  result.suite_file = SuiteFile(options);
  result.duration_scale = options.duration_scale;
  for (const SuiteScenario& s : plan) {
    for (const SkippedLane& skip : s.skipped) {
      log.warn("{}: lane '{}' left out: {}", s.name, skip.lane, skip.reason);
    }
  }

  CreateOutputDirectory(options.out_dir);
  std::error_code ec;
  std::string gnuplot;
  if (options.figures) {
    gnuplot = FindGnuplot();
    if (gnuplot.empty()) {
      log.warn(
          "gnuplot not found (install the Debian package gnuplot-nox): writing the "
          "figure4.gp scripts, but no PNG figures");
    }
  }
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  GnuplotRunner figures(gnuplot, cores, std::chrono::seconds(60));
  const std::uint32_t domain =
      options.domain_id ? *options.domain_id : 100 + static_cast<std::uint32_t>(::getpid() % 100);

  const std::string fit_dir = AbsoluteFitDir(ConfigOptionsFor(options.fit_dir));
  Progress progress(plan);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const SuiteScenario& s = plan[i];
    const std::string dir = options.out_dir + "/" + s.name;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir + "': " + ec.message());

    std::vector<SkippedLane> skipped_by_tuning;
    const core::ScenarioParams scenario = WithTunedLanes(s, dir, skipped_by_tuning, log);
    ScenarioRunOptions run;
    run.transport = s.transport;
    run.drop_data_percent = s.drop_data_percent;
    run.record_wire = s.recorder;
    run.domain_id = domain;
    run.topic_suffix = "_suite" + std::to_string(::getpid()) + "_" + std::to_string(i);
    run.timeout_s = options.timeout_s;
    run.fit_dir = fit_dir;
    run.duration_scale = options.duration_scale;
    run.on_lane_start = [&](std::size_t lane) {
      const std::string lanes = s.transport == Transport::kInProcess
                                    ? "lane " + std::to_string(lane + 1) + "/" +
                                          std::to_string(scenario.lanes.size()) + " '" +
                                          scenario.lanes[lane].name + "'"
                                    : "all " + std::to_string(scenario.lanes.size()) +
                                          " lanes over " + TransportName(s.transport);
      log.info("suite {}/{} {}: {} — about {} left", i + 1, plan.size(), s.name, lanes,
               Seconds(progress.remaining_s()));
    };
    run.on_lane_done = [&](std::size_t, double wall_s) {
      progress.LaneDone(scenario.duration_s, wall_s);
    };
    if (IsDds(s.transport)) {
      figures.WaitAll();  // leave the cores to the real-time processes
    }
    const auto scenario_start = std::chrono::steady_clock::now();
    SuiteScenarioResult entry;
    entry.plan = s;
    entry.plan.scenario = scenario;
    entry.plan.skipped.insert(entry.plan.skipped.end(), skipped_by_tuning.begin(),
                              skipped_by_tuning.end());
    entry.report = RunScenarioToDir(scenario, run, dir, log);
    entry.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - scenario_start).count();
    if (IsDds(s.transport)) {
      progress.DdsDone(s);
      for (const LaneReport& lane : entry.report.lanes) {
        if (lane.has_transport) entry.joint_summaries.push_back(TransportSummary(lane));
      }
    }

    WriteFileAtomically(dir + "/" + kFigureScript, Figure4Script(entry.report, kFigureFile));
    if (!gnuplot.empty()) {
      figures.Start(s.name, dir, kFigureScript, kFigureFile);
    } else {
      entry.figure_problem =
          options.figures ? "gnuplot not found (install gnuplot-nox)" : "--no-figures";
    }
    result.scenarios.push_back(entry);
  }

  for (const GnuplotRunner::Outcome& outcome : figures.WaitAll()) {
    for (SuiteScenarioResult& s : result.scenarios) {
      if (s.plan.name != outcome.key) continue;
      if (outcome.ok) {
        s.figure = s.plan.name + "/" + outcome.output;
      } else {
        s.figure_problem = outcome.problem;
        log.error("{}: no figure: {}", s.plan.name, outcome.problem);
      }
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteFileAtomically(options.out_dir + "/suite.json", SuiteJson(result));
  WriteFileAtomically(options.out_dir + "/suite.md", SuiteMarkdown(result));
  WriteFileAtomically(options.out_dir + "/readme_results.md", ReadmeResultsSection(result));
  std::fputs(PeakErrorPivot(result).c_str(), stdout);
  std::fflush(stdout);
  log.info(
      "suite: {} runs in {:.1f} s wall; wrote {}/suite.md, suite.json and one directory per "
      "run",
      result.scenarios.size(), result.wall_s, options.out_dir);
  std::size_t missing = 0;
  for (const SuiteScenarioResult& s : result.scenarios) missing += s.figure.empty() ? 1 : 0;
  if (missing > 0 && !gnuplot.empty()) {
    throw std::runtime_error(std::to_string(missing) + " figure(s) could not be made (see the " +
                             "errors above); the reports are complete");
  }
  return result;
}

}  // namespace stiction::cli
