#include "stiction/cli/compare_command.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "stiction/cli/dds_compare.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/report.h"
#include "stiction/cli/scenario_run.h"
#include "stiction/cli/subcommand.h"
#include "stiction/cli/suite.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/dds/clock.h"

namespace stiction::cli {

namespace {

std::int64_t SteadyClockNs() { return dds::SteadyClockNs(); }

std::vector<core::LaneResult> RunInProcess(const core::ScenarioParams& scenario,
                                           const ScenarioRunOptions& options,
                                           const std::string& out_dir, spdlog::logger& log) {
  std::vector<core::LaneResult> results;
  for (std::size_t i = 0; i < scenario.lanes.size(); ++i) {
    const core::LaneSpec& lane = scenario.lanes[i];
    if (options.on_lane_start) options.on_lane_start(i);
    log.debug("scenario {}: lane {}/{} '{}' ({}), {} s simulated", scenario.name, i + 1,
              scenario.lanes.size(), lane.name, lane.compensator.type, scenario.duration_s);
    LaneCsvWriter csv(out_dir + "/" + lane.name + ".csv");
    core::RunOptions run;
    run.clock = &SteadyClockNs;
    run.on_sample = [&csv](const core::LaneSample& s) { csv.Write(s); };
    const auto start = std::chrono::steady_clock::now();
    results.push_back(core::RunLane(scenario, lane, run));
    csv.Commit();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log.debug("lane '{}' done in {:.3f} s wall ({:.0f}× real time, CSV included)", lane.name,
              wall_s, scenario.duration_s / wall_s);
    if (options.on_lane_done) options.on_lane_done(i, wall_s);
  }
  return results;
}

}  // namespace

Report RunScenarioToDir(const core::ScenarioParams& scenario, const ScenarioRunOptions& options,
                        const std::string& out_dir, spdlog::logger& log) {
  std::vector<core::LaneResult> results;
  DdsRunResult dds_run;
  if (options.transport == Transport::kInProcess) {
    results = RunInProcess(scenario, options, out_dir, log);
  } else {
    DdsRunOptions dds;
    dds.realtime = options.transport == Transport::kDdsRealtime;
    dds.domain_id = options.domain_id;
    dds.topic_suffix = options.topic_suffix;
    dds.timeout_s = options.timeout_s;
    dds.rt_priority = options.rt_priority;
    dds.drop_data_percent = options.drop_data_percent;
    dds.joint_stall = options.joint_stall;
    dds.control_stall = options.control_stall;
    dds.allow_overcommit = options.allow_overcommit;
    dds.record_wire = options.record_wire;
    dds.fit_dir = options.fit_dir;
    dds.duration_scale = options.duration_scale;
    if (options.on_lane_start) options.on_lane_start(0);
    const auto start = std::chrono::steady_clock::now();
    dds.lanes_per_process = options.lanes_per_process;
    dds_run = RunLanesOverDds(scenario, dds, out_dir, log);
    results = dds_run.lanes;
    log.info("{}: {} lanes in {:.2f} s wall", TransportName(options.transport), results.size(),
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  Report report = BuildReport(scenario, TransportName(options.transport), results);
  report.processes = dds_run.processes;
  for (std::size_t i = 0; i < dds_run.transport.size() && i < report.lanes.size(); ++i) {
    report.lanes[i].has_transport = true;
    report.lanes[i].transport = dds_run.transport[i];
  }
  WriteFileAtomically(out_dir + "/report.json", ReportJson(report));
  WriteFileAtomically(out_dir + "/report.md", ReportMarkdown(report));
  return report;
}

namespace {

// --joint: the scenario rebased onto `joint_file`, validated whole before
// anything is written, then written as out_dir/scenario.yaml; returns its path.
std::string ScenarioOnJoint(const CompareOptions& options, const config::ConfigOptions& config) {
  config::LoadJointFile(options.joint_file);  // its errors name the joint file
  std::vector<config::LeftOutLane> left_out;
  const core::ScenarioParams original = config::LoadScenarioFile(
      options.scenario_file, config, options.leave_out_unfitted ? &left_out : nullptr);
  const std::string yaml =
      config::RebasedScenarioYaml(options.scenario_file, options.joint_file, original.seed, config);
  CreateOutputDirectory(options.out_dir);
  const std::string path = options.out_dir + "/scenario.yaml";
  WriteFileAtomically(path, yaml);
  return path;
}

}  // namespace

void RunCompare(const CompareOptions& options, spdlog::logger& log) {
  const config::ConfigOptions config = ConfigOptionsFor(options.fit_dir);
  std::vector<config::LeftOutLane> left_out;
  const std::string scenario_file =
      options.joint_file.empty() ? options.scenario_file : ScenarioOnJoint(options, config);
  if (!options.joint_file.empty()) {
    log.info("scenario {} on joint {}: {}", options.scenario_file, options.joint_file,
             scenario_file);
  }
  const core::ScenarioParams scenario = config::LoadScenarioFile(
      scenario_file, config, options.leave_out_unfitted ? &left_out : nullptr);
  for (const config::LeftOutLane& lane : left_out) {
    log.warn("{}: lane '{}' left out: {}; {}", scenario.name, lane.lane, lane.error.what(),
             MissingFitHint(lane.error));
  }

  CreateOutputDirectory(options.out_dir);

  ScenarioRunOptions run;
  run.transport = options.transport;
  run.domain_id = options.domain_id;
  run.timeout_s = options.timeout_s;
  run.rt_priority = options.rt_priority;
  run.drop_data_percent = options.drop_data_percent;
  run.joint_stall = options.joint_stall;
  run.control_stall = options.control_stall;
  run.allow_overcommit = options.allow_overcommit;
  run.lanes_per_process = options.lanes_per_process;
  run.record_wire = options.record_wire;
  run.fit_dir = AbsoluteFitDir(config);
  run.on_lane_start = [&](std::size_t i) {
    if (IsDds(options.transport)) return;
    const core::LaneSpec& lane = scenario.lanes[i];
    log.info("scenario {}: lane {}/{} '{}' ({}), {} s simulated", scenario.name, i + 1,
             scenario.lanes.size(), lane.name, lane.compensator.type, scenario.duration_s);
  };
  run.on_lane_done = [&](std::size_t i, double wall_s) {
    log.info("lane '{}' done in {:.3f} s wall ({:.0f}× real time, CSV included)",
             scenario.lanes[i].name, wall_s, scenario.duration_s / wall_s);
  };
  const Report report = RunScenarioToDir(scenario, run, options.out_dir, log);
  std::fputs(MarkdownTable(report).c_str(), stdout);
  std::fflush(stdout);
  log.info("wrote {}/report.json, report.md and {} lane CSVs", options.out_dir,
           report.lanes.size());
}

void AddCompareCommand(CLI::App& app, SubcommandList& list) {
  auto options = std::make_shared<CompareOptions>();
  auto suite = std::make_shared<SuiteOptions>();
  auto run_suite = std::make_shared<bool>(false);
  auto short_run = std::make_shared<bool>(false);
  auto out_given = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run a scenario's lanes (one compensator each) against identical joints, print the\n"
      "table and write report.json, report.md and one CSV per lane. With --suite, run every\n"
      "scenario of the comparison suite (config/scenarios/suite.yaml) and write one report:\n"
      "DIR/suite.md, DIR/suite.json and per scenario DIR/<scenario>/ with report.json,\n"
      "report.md, the lane CSVs and Figure-4-style plots (figure4.png, figure4.gp).\n"
      "Examples:\n"
      "  stiction compare --scenario config/scenarios/paper.yaml --out out/paper\n"
      "  stiction compare --suite --out out/suite");
  CLI::Option* scenario_opt =
      cmd->add_option("--scenario", options->scenario_file, "scenario YAML file")
          ->check(CLI::ExistingFile);
  CLI::Option* suite_opt =
      cmd->add_flag("--suite", *run_suite, "run the whole comparison suite (see --scenarios)");
  cmd->add_option("--joint", options->joint_file,
                  "joint YAML to run the scenario on instead of its own (e.g. a twin from "
                  "`stiction fit --joint-out`); written with the scenario as DIR/scenario.yaml")
      ->check(CLI::ExistingFile)
      ->excludes(suite_opt);
  suite_opt->excludes(scenario_opt);
  cmd->add_option("--out", *out_given, "output directory (default: out, with --suite out/suite)");
  cmd->add_option("--transport", options->transport,
                  "inproc (one process) | dds-lockstep | dds-realtime (one process per "
                  "participant); with --suite each entry says its own")
      ->transform(TransportOption())
      ->excludes(suite_opt)
      ->default_str(TransportName(Transport::kInProcess));
  CLI::Option* domain_opt =
      cmd->add_option("--domain", options->domain_id, "DDS domain id for the dds transports")
          ->check(CLI::Range(0, 232))
          ->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s,
                  "bound on a DDS run [s wall] (default 60 + duration·2)")
      ->check(PositiveNumber());
  cmd->add_option("--rt-priority", options->rt_priority,
                  "DDS transports: SCHED_FIFO priority of joints and controllers (1..99, needs "
                  "root: 0: none; default: 50 for dds-realtime when run as root)")
      ->check(CLI::Range(0, 99));
  cmd->add_option("--drop-data-percent", options->drop_data_percent,
                  "DDS transports, fault injection: nodes on the UDP-only profile with Fast "
                  "DDS's test transport dropping this % of DATA messages")
      ->check(CLI::Range(0, 100));
  auto stall_ms = std::make_shared<double>(0.0);
  auto stall_at_s = std::make_shared<double>(0.0);
  auto stall_node = std::make_shared<std::string>("joint");
  cmd->add_option("--inject-stall-ms", *stall_ms,
                  "DDS transports, fault injection: every lane's joint (or controller, see "
                  "--inject-stall-node) stalls its loop this long once")
      ->check(CLI::Range(0.0, 60000.0))
      ->excludes(suite_opt);
  cmd->add_option("--inject-stall-at-s", *stall_at_s, "... at this simulated time [s]")
      ->check(CLI::NonNegativeNumber)
      ->excludes(suite_opt);
  cmd->add_option("--inject-stall-node", *stall_node, "joint | control")
      ->check(CLI::IsMember({"joint", "control"}))
      ->capture_default_str()
      ->excludes(suite_opt);
  cmd->add_flag("--allow-overcommit", options->allow_overcommit,
                "dds-realtime: run even more lanes than the cores can hold (the nodes step "
                "down from SCHED_FIFO, then stop, when overloaded)");
  cmd->add_option("--lanes-per-process", options->lanes_per_process,
                  "DDS transports: lanes per joint process and per controller process (default "
                  "0: every lane in one of each; 1: a pair of processes per lane)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(suite_opt);
  cmd->add_flag("!--no-recorder", options->record_wire,
                "DDS transports: start no recorder (it checks the wire and costs about a "
                "joint's CPU; the report comes from the nodes' own records)")
      ->excludes(suite_opt);
  AddFitDirOption(*cmd, options->fit_dir);
  cmd->add_flag("--leave-out-unfitted", options->leave_out_unfitted,
                "leave out (with a warning) the lanes whose fitted friction file does not "
                "exist yet, as --suite does, instead of failing")
      ->excludes(suite_opt);
  cmd->add_option("--scenarios", suite->scenarios_dir,
                  "with --suite: the directory holding suite.yaml and its scenarios")
      ->check(CLI::ExistingDirectory)
      ->needs(suite_opt)
      ->default_str(DefaultConfigDir() + "/scenarios");
  CLI::Option* scale_opt =
      cmd->add_option("--duration-scale", suite->duration_scale,
                      "with --suite: multiply every duration (and the steady-state start, drift "
                      "and load-step times) by X; for quick looks")
          ->check(PositiveNumber())
          ->needs(suite_opt);
  cmd->add_flag("--short", *short_run, "with --suite: the same as --duration-scale 0.1")
      ->needs(suite_opt)
      ->excludes(scale_opt);
  cmd->add_flag("!--no-figures", suite->figures, "with --suite: write no PNGs (scripts still)")
      ->needs(suite_opt);
  cmd->callback([=] {
    if (!*run_suite && options->scenario_file.empty()) throw CLI::RequiredError("--scenario");
  });
  list.push_back({cmd, [=](spdlog::logger& log) {
                    if (*run_suite) {
                      suite->out_dir = out_given->empty() ? "out/suite" : *out_given;
                      if (suite->scenarios_dir.empty()) {
                        suite->scenarios_dir = DefaultConfigDir() + "/scenarios";
                      }
                      if (*short_run) suite->duration_scale = 0.1;
                      if (domain_opt->count() > 0) suite->domain_id = options->domain_id;
                      suite->timeout_s = options->timeout_s;
                      suite->fit_dir = options->fit_dir;
                      RunSuite(*suite, log);
                      return kExitOk;
                    }
                    if (!out_given->empty()) options->out_dir = *out_given;
                    const dds::StallInjection stall{*stall_ms * 1e-3, *stall_at_s};
                    if (*stall_node == "joint") {
                      options->joint_stall = stall;
                    } else {
                      options->control_stall = stall;
                    }
                    RunCompare(*options, log);
                    return kExitOk;
                  }});
}

}  // namespace stiction::cli
