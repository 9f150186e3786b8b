// `stiction excite` and `stiction fit`: the identification pipeline's
// in-process experiments and the offline Ceres fits (identification/).

#include "stiction/cli/identify_commands.h"

#include <glog/logging.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "stiction/cli/dds_compare.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/core/config.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

namespace stiction::cli {

namespace {

void CreateDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
}

struct Experiment {
  const char* name;  // --experiment
  const char* file;  // scenario file in the experiments directory, and the CSV's stem
};
constexpr Experiment kExperiments[] = {{"velocity-sweep", "velocity_sweep"},
                                       {"presliding", "presliding"},
                                       {"trajectory", "trajectory"}};

void PrintWritten(const std::string& path, const core::ScenarioParams& scenario,
                  const std::string& how) {
  std::printf("wrote %s: %s, %llu samples, %.3f s simulated, %s\n", path.c_str(),
              identification::ExperimentName(scenario).c_str(),
              static_cast<unsigned long long>(scenario.Cycles()),
              static_cast<double>(scenario.Cycles()) * scenario.servo_period_s, how.c_str());
  std::fflush(stdout);
}

// In process: the scenario's lane, streamed into the lane CSV.
void ExciteInProcess(const core::ScenarioParams& scenario, const std::string& csv_path) {
  LaneCsvWriter csv(csv_path);
  identification::RunExperiment(scenario, [&csv](const core::LaneSample& s) { csv.Write(s); });
  csv.Commit();
  PrintWritten(csv_path, scenario, "in process");
}

// Over DDS: the rebased scenario file runs as recorder + joint + controller;
// the lane CSV is what the recorder saw.
void ExciteOverDds(const ExciteOptions& options, const std::string& source_file,
                   const std::string& stem, const std::string& csv_path, spdlog::logger& log) {
  const std::string scenarios_dir = options.out_dir + "/scenarios";
  CreateDirectory(scenarios_dir);
  const std::string scenario_file = scenarios_dir + "/" + stem + ".yaml";
  const core::ConfigOptions config = ConfigOptionsFor(options.fit_dir);
  WriteFileAtomically(scenario_file, core::RebasedScenarioYaml(source_file, options.joint_file,
                                                               options.seed, config));
  const core::ScenarioParams scenario = core::LoadScenarioFile(scenario_file, config);
  DdsRunOptions dds;
  dds.fit_dir = AbsoluteFitDir(config);
  dds.realtime = false;
  dds.domain_id = options.domain_id;
  dds.timeout_s = options.timeout_s;
  dds.qos_file = DefaultConfigDir() + "/qos/identification.xml";
  dds.profile = "identification";
  dds.lanes_from_recorder = true;
  const std::string run_dir = options.out_dir + "/dds/" + stem;
  CreateDirectory(run_dir);
  RunLanesOverDds(scenario, dds, run_dir, log);
  std::filesystem::rename(run_dir + "/" + scenario.lanes.front().name + ".csv", csv_path);
  PrintWritten(
      csv_path, scenario,
      "recorded on the wire (dds-lockstep, domain " + std::to_string(options.domain_id) + ")");
}

core::FrictionModelType ModelType(const std::string& name) {
  if (name == "coulomb-viscous") return core::FrictionModelType::kCoulombViscous;
  if (name == "stribeck") return core::FrictionModelType::kStribeck;
  if (name == "lugre") return core::FrictionModelType::kLuGre;
  throw core::ConfigError("--model " + name + " must be one of: coulomb-viscous, stribeck, lugre");
}

}  // namespace

void RunExcite(const ExciteOptions& options, spdlog::logger& log) {
  const bool all = options.experiment == "all";
  if (options.transport != "inproc" && options.transport != "dds-lockstep") {
    throw core::ConfigError("--transport " + options.transport +
                            " must be one of: inproc, dds-lockstep");
  }
  const std::string dir = options.experiments_dir.empty()
                              ? DefaultConfigDir() + "/scenarios/identification"
                              : options.experiments_dir;
  // Every scenario is loaded (and so validated) before anything runs.
  std::vector<std::pair<const Experiment*, core::ScenarioParams>> runs;
  for (const Experiment& e : kExperiments) {
    if (!all && options.experiment != e.name) continue;
    const std::string file = dir + "/" + e.file + ".yaml";
    core::ScenarioParams scenario = core::LoadScenarioFile(file, ConfigOptionsFor(options.fit_dir));
    if (scenario.lanes.size() != 1) {
      throw core::ConfigError(file + ": an identification scenario has exactly one lane, not " +
                              std::to_string(scenario.lanes.size()));
    }
    if (identification::ExperimentName(scenario) != e.name) {
      throw core::ConfigError(file + ": is a " + identification::ExperimentName(scenario) +
                              " experiment, expected " + e.name);
    }
    if (!options.joint_file.empty()) scenario.joint = core::LoadJointFile(options.joint_file);
    scenario.seed = options.seed;
    runs.emplace_back(&e, std::move(scenario));
  }
  if (runs.empty()) {
    throw core::ConfigError("--experiment " + options.experiment +
                            " must be one of: velocity-sweep, presliding, trajectory, all");
  }
  CreateDirectory(options.out_dir);
  log.info("excite {} ({}) from {} into {}", options.experiment, options.transport, dir,
           options.out_dir);
  for (const auto& [experiment, scenario] : runs) {
    const std::string csv_path = options.out_dir + "/" + experiment->file + ".csv";
    log.info("{}: {:.1f} s simulated ({})", experiment->name, scenario.duration_s,
             scenario.source_file);
    if (options.transport == "inproc") {
      ExciteInProcess(scenario, csv_path);
    } else {
      ExciteOverDds(options, scenario.source_file, experiment->file, csv_path, log);
    }
  }
}

int RunFit(const FitCommandOptions& options, spdlog::logger& log) {
  // Ceres logs through glog; its one message here ("Covariance matrix is
  // near rank deficient") is what the summary table reports per parameter.
  FLAGS_minloglevel = google::GLOG_FATAL;
  identification::FitOptions fit;
  fit.model = ModelType(options.model);
  fit.huber_scale_nm = options.huber_scale_nm;
  fit.known_inertia_kg_m2 = options.inertia_kg_m2;
  fit.max_iterations = options.max_iterations;
  fit.trajectory_observer_hz = options.trajectory_observer_hz;
  fit.refine_static_in_dynamic_stage = options.refine_static;
  fit.on_progress = [&log](const identification::FitProgress& p) {
    log.info("fit [{}] iteration {:3d}: cost {:.6e}, |gradient| {:.3e}, |step| {:.3e}", p.stage,
             p.iteration, p.cost, p.gradient_max_norm, p.step_norm);
    return true;
  };
  try {
    fit.Validate();
  } catch (const core::ValidationError& e) {
    throw core::ConfigError(std::string("fit options: ") + e.what());
  }

  std::vector<identification::Recording> recordings;
  for (const std::string& file : options.data_files) {
    recordings.push_back(identification::ReadLaneCsv(file));
    const identification::Recording& r = recordings.back();
    log.info("read {}: {} samples, {} data", file, r.size(),
             identification::RecordingKindName(identification::ClassifyRecording(r)));
  }
  log.info("fitting {} to {} file(s)", options.model, recordings.size());
  const identification::FitResult result = identification::FitFriction(recordings, fit);
  std::fputs(identification::FitSummaryTable(result).c_str(), stdout);
  std::fflush(stdout);
  if (!result.usable) {
    log.error("fit not usable, {} not written: {}", options.out_file, result.failure);
    return kExitRuntime;
  }
  for (const identification::ParameterEstimate& p : result.parameters) {
    if (!p.identifiable) log.warn("{}: not identifiable from this data", p.name);
  }
  WriteFileAtomically(options.out_file, identification::FittedYaml(result));
  log.info("wrote {}", options.out_file);
  return kExitOk;
}

void AddExciteCommand(CLI::App& app, SubcommandList& list) {
  auto options = std::make_shared<ExciteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "excite",
      "Run the identification experiments (the scenarios in config/scenarios/identification)\n"
      "on the joint, in process or over DDS with the recorder, and write them as lane CSVs.\n"
      "Examples:\n"
      "  stiction excite --experiment all --out out/identification\n"
      "  stiction excite --experiment all --transport dds-lockstep --domain 7 --out out/id-wire");
  cmd->add_option("--experiment", options->experiment,
                  "velocity-sweep | presliding | trajectory | all")
      ->check(CLI::IsMember({"velocity-sweep", "presliding", "trajectory", "all"}))
      ->capture_default_str();
  cmd->add_option(
         "--experiments", options->experiments_dir,
         "directory of the experiment scenarios (default: config/scenarios/identification)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--joint", options->joint_file,
                  "joint YAML file; replaces the experiment scenarios' joint")
      ->check(CLI::ExistingFile);
  AddFitDirOption(*cmd, options->fit_dir);
  cmd->add_option("--out", options->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--seed", options->seed, "encoder noise seed")->capture_default_str();
  cmd->add_option("--transport", options->transport,
                  "inproc | dds-lockstep (recorder + joint + controller processes; the CSVs are "
                  "what the recorder saw)")
      ->check(CLI::IsMember({"inproc", "dds-lockstep"}))
      ->capture_default_str();
  cmd->add_option("--domain", options->domain_id, "DDS domain id for dds-lockstep")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s,
                  "bound on each DDS run [s wall] (default 60 + duration·2)")
      ->check(PositiveNumber());
  list.push_back({cmd, [options](spdlog::logger& log) {
                    RunExcite(*options, log);
                    return kExitOk;
                  }});
}

void AddFitCommand(CLI::App& app, SubcommandList& list) {
  auto options = std::make_shared<FitCommandOptions>();
  auto inertia = std::make_shared<double>(0.0);
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Fit a friction model to recorded lane CSVs with Ceres and write fitted.yaml (only if\n"
      "the fit is usable). Static models use the velocity sweep; lugre also needs presliding\n"
      "or trajectory data for sigma0, sigma1.\n"
      "Examples:\n"
      "  stiction fit --data out/id/velocity_sweep.csv --data out/id/presliding.csv \\\n"
      "               --model lugre --out out/id/fitted.yaml\n"
      "  stiction fit --data out/id/velocity_sweep.csv --data out/id/presliding.csv \\\n"
      "               --data out/id/trajectory.csv --refine-static --model lugre --out "
      "out/id/all.yaml");
  cmd->add_option("--data", options->data_files, "lane CSV file (repeatable)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", options->model, "coulomb-viscous | stribeck | lugre")
      ->check(CLI::IsMember({"coulomb-viscous", "stribeck", "lugre"}))
      ->capture_default_str();
  cmd->add_option("--out", options->out_file, "fitted YAML to write")->required();
  cmd->add_option("--huber-scale-nm", options->huber_scale_nm,
                  "Huber loss on the sweep residuals with this scale [N·m]; 0 = least squares")
      ->capture_default_str();
  CLI::Option* inertia_option = cmd->add_option(
      "--inertia-kg-m2", *inertia, "known inertia, held fixed in the lugre fit (default: fitted)");
  cmd->add_option("--max-iterations", options->max_iterations, "Ceres iterations per stage")
      ->capture_default_str();
  cmd->add_option("--trajectory-observer-hz", options->trajectory_observer_hz,
                  "trajectory runs enter the lugre fit as prediction error through an\n"
                  "output-injection observer: one solve per bandwidth [Hz], each from the last\n"
                  "one's estimate (e.g. 100,20); 0 = pure simulation error")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--refine-static", options->refine_static,
                "lugre: fit all seven parameters (Fc, Fs, vs, sigma2 too) in the dynamic stage,\n"
                "from the sweep's estimate; give presliding and trajectory data together");
  list.push_back({cmd, [options, inertia, inertia_option](spdlog::logger& log) {
                    if (inertia_option->count() > 0) options->inertia_kg_m2 = *inertia;
                    return RunFit(*options, log);
                  }});
}

}  // namespace stiction::cli
