// `stiction excite` and `stiction fit`: the identification pipeline's
// in-process experiments and the offline Ceres fits (identification/).

#include "stiction/cli/identify_commands.h"

#include <glog/logging.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "stiction/cli/dds_compare.h"
#include "stiction/cli/field_flags.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/fit_plots.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/drive_log.h"
#include "stiction/identification/excitation_plan.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"
#include "stiction/identification/fit_adequacy.h"
#include "stiction/identification/model_selection.h"
#include "stiction/identification/recording.h"
#include "stiction/identification/twin.h"

namespace stiction::cli {

namespace {

// The fields of identification::ExcitationLimits that `stiction excite
// --plan` sets by flag.
constexpr FieldFlag kExcitePlanFlags[] = {
    {"max_speed_rad_s", "--max-speed-rad-s"},
    {"max_torque_nm", "--max-torque-nm"},
    {"duration_s", "--duration-s"},
};

// The fields of identification::DriveLogOptions that `stiction fit` sets by
// flag (--columns, --units, --experiment: the text ParseDriveLog* read).
constexpr FieldFlag kDriveLogFlags[] = {
    {"columns", "--columns"},
    {"units", "--units"},
    {"experiment", "--experiment"},
};

// The fields of identification::TwinOptions that `stiction fit --joint-out`
// sets by flag.
constexpr FieldFlag kTwinFlags[] = {
    {"torque_limit_nm", "--torque-limit-nm"},
    {"inertia_kg_m2", "--inertia-kg-m2"},
};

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
// `loop`, if set, replaces the lane's compensator in the file that runs (the
// sweep's loop sized for the joint, the presliding profile capped).
void ExciteOverDds(const ExciteOptions& options, const std::string& source_file,
                   const core::CompensatorParams* loop, const std::string& stem,
                   const std::string& csv_path, spdlog::logger& log) {
  const std::string scenarios_dir = options.out_dir + "/scenarios";
  CreateOutputDirectory(scenarios_dir);
  const std::string scenario_file = scenarios_dir + "/" + stem + ".yaml";
  const config::ConfigOptions config = ConfigOptionsFor(options.fit_dir);
  std::string rebased =
      config::RebasedScenarioYaml(source_file, options.joint_file, options.seed, config);
  if (loop != nullptr) {
    YAML::Node root = YAML::Load(rebased);
    root["lanes"][0]["compensator"] = YAML::Load(config::CompensatorYaml(*loop, scenarios_dir));
    YAML::Emitter out;
    out.SetDoublePrecision(17);
    out << root;
    rebased = rebased.substr(0, rebased.find('\n') + 1) +
              "# The lane's compensator as stiction excite ran it (sized for the joint)\n" +
              out.c_str() + "\n";
  }
  WriteFileAtomically(scenario_file, rebased);
  const core::ScenarioParams scenario = config::LoadScenarioFile(scenario_file, config);
  DdsRunOptions dds;
  dds.fit_dir = AbsoluteFitDir(config);
  dds.realtime = false;
  dds.domain_id = options.domain_id;
  dds.timeout_s = options.timeout_s;
  dds.qos_file = DefaultConfigDir() + "/qos/identification.xml";
  dds.profile = "identification";
  dds.lanes_from_recorder = true;
  const std::string run_dir = options.out_dir + "/dds/" + stem;
  CreateOutputDirectory(run_dir);
  RunLanesOverDds(scenario, dds, run_dir, log);
  std::filesystem::rename(run_dir + "/" + scenario.lanes.front().name + ".csv", csv_path);
  PrintWritten(
      csv_path, scenario,
      "recorded on the wire (dds-lockstep, domain " + std::to_string(options.domain_id) + ")");
}

// `text` with "# " before each line.
std::string CommentLines(const std::string& text) {
  std::string out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    out += "# " + text.substr(begin, end - begin) + "\n";
    begin = end + 1;
  }
  return out;
}

core::FrictionModelType ModelType(const std::string& name) {
  if (name == "coulomb-viscous") return core::FrictionModelType::kCoulombViscous;
  if (name == "stribeck") return core::FrictionModelType::kStribeck;
  if (name == "lugre") return core::FrictionModelType::kLuGre;
  throw core::ConfigError("--model " + name + " must be one of: coulomb-viscous, stribeck, lugre");
}

// `excite --plan`: the shipped sweep and presliding experiments as CSVs for
// a real drive.
void WritePlan(const ExciteOptions& options, const std::string& dir) {
  const core::ScenarioParams sweep = config::LoadScenarioFile(dir + "/velocity_sweep.yaml");
  const core::ScenarioParams presliding = config::LoadScenarioFile(dir + "/presliding.yaml");
  if (identification::ExperimentName(sweep) != "velocity-sweep" ||
      identification::ExperimentName(presliding) != "presliding") {
    throw core::ConfigError(dir + ": velocity_sweep.yaml and presliding.yaml must be the " +
                            "velocity-sweep and presliding experiments");
  }
  identification::ExcitationLimits limits;
  limits.max_speed_rad_s = options.max_speed_rad_s;
  limits.max_torque_nm = options.max_torque_nm;
  limits.duration_s = options.duration_s;
  const identification::ExcitationPlan plan = WithFlagNames(kExcitePlanFlags, [&] {
    return identification::PlanExcitation(
        sweep.trajectory.sweep,
        presliding.lanes.front().compensator.Get<core::TorqueProfileCompensator>(), limits);
  });
  CreateOutputDirectory(options.out_dir);
  const std::pair<std::string, std::string> files[] = {
      {"velocity_sweep_reference.csv", identification::SweepReferenceCsv(plan)},
      {"presliding_torque.csv", identification::PreslidingTorqueCsv(plan)},
      {"README.txt", identification::ExcitationReadme(plan)}};
  for (const auto& [name, text] : files) {
    const std::string path = options.out_dir + "/" + name;
    WriteFileAtomically(path, text);
    std::printf("wrote %s\n", path.c_str());
  }
  std::printf(
      "sweep: %zu plateaus, %.6g to %.6g rad/s, %.1f s; presliding: peak %.6g N·m, %.1f s\n",
      plan.sweep.Speeds().size(), plan.sweep.min_speed_rad_s, plan.sweep.max_speed_rad_s,
      plan.sweep.Duration(), plan.presliding.peak_torque_nm, plan.presliding.Duration());
  for (const std::string& a : plan.adjustments) std::printf("  adjusted: %s\n", a.c_str());
  std::fflush(stdout);
}

}  // namespace

void RunExcite(const ExciteOptions& options, spdlog::logger& log) {
  if (options.plan) {
    WritePlan(options, options.experiments_dir.empty()
                           ? DefaultConfigDir() + "/scenarios/identification"
                           : options.experiments_dir);
    return;
  }
  if (options.max_speed_rad_s || options.duration_s) {
    throw core::ConfigError("--max-speed-rad-s and --duration-s shape the --plan: give --plan");
  }
  const bool all = options.experiment == "all";
  if (options.max_torque_nm && !all && options.experiment != "presliding") {
    throw core::ConfigError("--max-torque-nm caps the presliding run's peak torque: --experiment " +
                            options.experiment + " runs no presliding");
  }
  if (options.transport == Transport::kDdsRealtime) {
    throw core::ConfigError(
        "--transport dds-realtime: an excitation must record every cycle; "
        "use inproc or dds-lockstep");
  }
  const std::string dir = options.experiments_dir.empty()
                              ? DefaultConfigDir() + "/scenarios/identification"
                              : options.experiments_dir;
  // Every scenario is loaded (and so validated) before anything runs.
  struct Run {
    const Experiment* experiment;
    core::ScenarioParams scenario;
    bool compensator_changed;  // from the file's (over DDS the file that runs says so)
  };
  std::vector<Run> runs;
  for (const Experiment& e : kExperiments) {
    if (!all && options.experiment != e.name) continue;
    const std::string file = dir + "/" + e.file + ".yaml";
    core::ScenarioParams scenario =
        config::LoadScenarioFile(file, ConfigOptionsFor(options.fit_dir));
    if (scenario.lanes.size() != 1) {
      throw core::ConfigError(file + ": an identification scenario has exactly one lane, not " +
                              std::to_string(scenario.lanes.size()));
    }
    if (identification::ExperimentName(scenario) != e.name) {
      throw core::ConfigError(file + ": is a " + identification::ExperimentName(scenario) +
                              " experiment, expected " + e.name);
    }
    const double designed_inertia_kg_m2 = scenario.lanes.front().joint.inertia_kg_m2;
    if (!options.joint_file.empty()) {
      scenario.joint = config::LoadJointFile(options.joint_file);
      core::InheritScenarioJointAndTrajectory(scenario);
    }
    scenario.seed = options.seed;
    bool changed = false;
    core::LaneSpec& lane = scenario.lanes.front();
    const core::FeedbackParams* loop = lane.compensator.Find<core::PdCompensator>();
    if (e.name == std::string("velocity-sweep") && loop != nullptr) {
      // The sweep's loop was sized for the experiment file's joint: on
      // another joint it keeps its poles (kv scaled with the inertia).
      const core::FeedbackParams sized = identification::SweepLoopForInertia(
          *loop, designed_inertia_kg_m2, lane.joint.inertia_kg_m2);
      if (sized.kv_nm_s_rad != loop->kv_nm_s_rad) {
        std::printf(
            "velocity-sweep: loop sized for the joint's M = %.6g kg·m² (the experiment's is for "
            "%.6g): kv %.6g -> %.6g N·m·s/rad, lambda %.6g /s kept (the same closed-loop poles)\n",
            lane.joint.inertia_kg_m2, designed_inertia_kg_m2, loop->kv_nm_s_rad, sized.kv_nm_s_rad,
            sized.lambda_per_s);
        lane.compensator = core::CompensatorParams::Of<core::PdCompensator>(sized);
        changed = true;
      }
    }
    const core::TorqueProfileParams* profile =
        lane.compensator.Find<core::TorqueProfileCompensator>();
    if (options.max_torque_nm && profile != nullptr) {
      std::vector<std::string> adjusted;
      const core::TorqueProfileParams capped = WithFlagNames(kExcitePlanFlags, [&] {
        return identification::CapPreslidingTorque(*profile, *options.max_torque_nm, &adjusted);
      });
      for (const std::string& a : adjusted)
        std::printf("adjusted: %s (--max-torque-nm)\n", a.c_str());
      if (!adjusted.empty()) {
        lane.compensator = core::CompensatorParams::Of<core::TorqueProfileCompensator>(capped);
        changed = true;
      }
    }
    runs.push_back({&e, std::move(scenario), changed});
  }
  if (runs.empty()) {
    throw core::ConfigError("--experiment " + options.experiment +
                            " must be one of: velocity-sweep, presliding, trajectory, all");
  }
  CreateOutputDirectory(options.out_dir);
  log.info("excite {} ({}) from {} into {}", options.experiment, TransportName(options.transport),
           dir, options.out_dir);
  for (const Run& run : runs) {
    const std::string csv_path = options.out_dir + "/" + run.experiment->file + ".csv";
    log.info("{}: {:.1f} s simulated ({})", run.experiment->name, run.scenario.duration_s,
             run.scenario.source_file);
    if (options.transport == Transport::kInProcess) {
      ExciteInProcess(run.scenario, csv_path);
    } else {
      ExciteOverDds(options, run.scenario.source_file,
                    run.compensator_changed ? &run.scenario.lanes.front().compensator : nullptr,
                    run.experiment->file, csv_path, log);
    }
  }
}

int RunFit(const FitCommandOptions& options, spdlog::logger& log) {
  // Ceres logs through glog; its one message here ("Covariance matrix is
  // near rank deficient") is what the summary table reports per parameter.
  FLAGS_minloglevel = google::GLOG_FATAL;
  // --model a,b,c: each is fitted, and the recommended one written.
  std::vector<core::FrictionModelType> models;
  {
    std::size_t begin = 0;
    while (begin <= options.model.size()) {
      const std::size_t end = std::min(options.model.find(',', begin), options.model.size());
      models.push_back(ModelType(options.model.substr(begin, end - begin)));
      begin = end + 1;
    }
  }
  identification::FitOptions fit;
  fit.model = models.front();
  fit.huber_scale_nm = options.huber_scale_nm;
  fit.known_inertia_kg_m2 = options.inertia_kg_m2;
  fit.viscous_nm_s_rad = options.viscous_nm_s_rad;
  fit.known_stiffness_nm_rad = options.stiffness_nm_rad;
  fit.known_gravity_nm = options.gravity_nm;
  fit.known_load_nm = options.load_nm;
  fit.max_iterations = options.max_iterations;
  fit.trajectory_observer_hz = options.trajectory_observer_hz;
  fit.refine_static_in_dynamic_stage = options.refine_static;
  fit.simulation_substeps = options.simulation_substeps;
  fit.richardson_extrapolation = !options.no_extrapolation;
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

  if (options.columns.empty() && (!options.units.empty() || options.experiment != "auto")) {
    throw core::ConfigError(
        "--units and --experiment describe a drive log: give its --columns too");
  }
  if (!options.joint_out.empty() && !options.torque_limit_nm) {
    throw core::ConfigError("--joint-out needs the drive's torque limit: give --torque-limit-nm");
  }
  std::vector<identification::Recording> recordings;
  long counts_per_rev = 0;
  if (!options.columns.empty()) {
    // Everything is read and checked before anything is fitted or written.
    identification::DriveLogOptions import;
    WithFlagNames(kDriveLogFlags, [&] {
      import.columns = identification::ParseDriveLogColumns(options.columns);
      import.units = identification::ParseDriveLogUnits(options.units);
      import.experiment = identification::ParseExperimentHint(options.experiment);
    });
    import.min_plateau_samples = fit.min_plateau_samples;
    for (const std::string& file : options.data_files) {
      identification::DriveLogImport imported = WithFlagNames(
          kDriveLogFlags, [&] { return identification::ImportDriveLog(file, import); });
      std::printf("%s: %zu rows, %s\n", file.c_str(), imported.rows,
                  identification::RecordingKindName(imported.kind));
      for (const std::string& note : imported.notes) std::printf("  %s\n", note.c_str());
      if (imported.counts_per_rev > 0 && counts_per_rev > 0 &&
          imported.counts_per_rev != counts_per_rev) {
        throw core::ConfigError(file + ": encoder of " + std::to_string(imported.counts_per_rev) +
                                " counts/rev, the other logs' has " +
                                std::to_string(counts_per_rev));
      }
      if (imported.counts_per_rev > 0) counts_per_rev = imported.counts_per_rev;
      recordings.push_back(std::move(imported.recording));
    }
    std::fflush(stdout);
  } else {
    for (const std::string& file : options.data_files) {
      recordings.push_back(identification::ReadLaneCsv(file));
      const identification::Recording& r = recordings.back();
      log.info("read {}: {} samples, {} data", file, r.size(),
               identification::RecordingKindName(identification::ClassifyRecording(r)));
    }
  }
  // The outputs' directories are made (or refused) once the data is read and checked, before a fit
  // that may take minutes, not found missing after it.
  RequireWritableDirectory(std::filesystem::path(options.out_file).parent_path().string(), "--out");
  if (!options.joint_out.empty()) {
    RequireWritableDirectory(std::filesystem::path(options.joint_out).parent_path().string(),
                             "--joint-out");
  }
  log.info("fitting {} to {} file(s)", options.model, recordings.size());
  identification::FitResult result;
  // Comment lines appended to the fitted file: what the fit printed about the
  // choice of model, so that the file says why it holds this model.
  std::string notes;
  if (models.size() == 1) {
    result = identification::FitFriction(recordings, fit);
  } else {
    std::vector<identification::Candidate> candidates;
    for (const core::FrictionModelType model : models) {
      identification::Candidate c;
      c.model = model;
      fit.model = model;
      try {
        c.result = identification::FitFriction(recordings, fit);
        c.fitted = true;
      } catch (const core::ConfigError& e) {
        c.why_not = e.what();  // the data cannot determine this model
      }
      candidates.push_back(std::move(c));
    }
    const std::string table = identification::ModelSelectionTable(candidates);
    std::fputs(table.c_str(), stdout);
    notes += "# Model selection (stiction fit --model " + options.model + "), on the same data:\n" +
             CommentLines(table);
    bool any = false;
    for (const identification::Candidate& c : candidates)
      any = any || (c.fitted && c.result.usable);
    if (!any) {
      log.error("no model fit is usable, {} not written", options.out_file);
      return kExitRuntime;
    }
    const identification::Recommendation pick = identification::RecommendModel(candidates);
    std::printf("\nrecommended: %s\n\n", pick.reason.c_str());
    notes += "# recommended: " + pick.reason + "\n";
    result = candidates[pick.index].result;
    fit.model = candidates[pick.index].model;
  }
  std::fputs(identification::FitSummaryTable(result).c_str(), stdout);
  std::fflush(stdout);
  if (!result.usable) {
    log.error("fit not usable, {} not written: {}", options.out_file, result.failure);
    return kExitRuntime;
  }
  // Whether the model explains the data: each stage's residual against the
  // data's noise floor and scale (identification/fit_adequacy.h).
  const identification::FitAdequacy adequacy = identification::AssessFit(result, recordings, fit);
  const std::string verdict = identification::FitAdequacyText(adequacy, fit.model);
  std::printf("\n%s\n", verdict.c_str());
  std::fflush(stdout);
  if (!adequacy.explained) {
    log.warn("the fitted {} model does not explain the data (see the report above and in {})",
             core::FrictionModelName(fit.model), options.out_file);
  }
  notes += "# Does the model explain the data?\n" + CommentLines(verdict);
  for (const identification::ParameterEstimate& p : result.parameters) {
    if (p.identifiable) continue;
    const std::string experiment = identification::ExperimentThatIdentifies(p.name);
    log.warn("{}: not identifiable from this data{}", p.name,
             experiment.empty() ? "" : "; " + experiment + " would identify it");
  }
  WriteFileAtomically(options.out_file, identification::FittedYaml(result) + notes);
  log.info("wrote {}", options.out_file);
  if (!options.joint_out.empty()) {
    identification::TwinOptions twin;
    twin.torque_limit_nm = *options.torque_limit_nm;
    twin.counts_per_rev = counts_per_rev;
    twin.inertia_kg_m2 = options.inertia_kg_m2;
    const std::string twin_yaml =
        WithFlagNames(kTwinFlags, [&] { return identification::TwinJointYaml(result, twin); });
    WriteFileAtomically(options.joint_out, twin_yaml);
    std::printf("wrote %s (digital twin: use it as a scenario's joint:)\n",
                options.joint_out.c_str());
    std::fflush(stdout);
  }
  if (!options.plots_dir.empty()) {
    for (const std::string& png : WriteFitPlots(options.plots_dir, recordings, result, fit)) {
      std::printf("wrote %s\n", png.c_str());
    }
    std::fflush(stdout);
  }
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
      "  stiction excite --experiment all --transport dds-lockstep --domain 7 --out out/id-wire\n"
      "  stiction excite --joint config/joints/arm_j1.yaml --max-torque-nm 0.19 --out out/arm_j1\n"
      "  stiction excite --plan --max-speed-rad-s 0.5 --max-torque-nm 0.4 --out out/drive-plan\n"
      "On a --joint other than the experiments' own, the velocity sweep's loop gain kv is\n"
      "scaled with the joint's inertia (the same closed-loop poles).");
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
      ->transform(TransportOption({Transport::kInProcess, Transport::kDdsLockstep}))
      ->default_str(TransportName(Transport::kInProcess));
  cmd->add_option("--domain", options->domain_id, "DDS domain id for dds-lockstep")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s,
                  "bound on each DDS run [s wall] (default 60 + duration·2)")
      ->check(PositiveNumber());
  cmd->add_flag("--plan", options->plan,
                "run nothing: write the sweep reference and the presliding torque profile as\n"
                "CSV to play on a real drive, and README.txt (what to record, at what rate)");
  auto limits = std::make_shared<std::array<double, 3>>();
  CLI::Option* speed = cmd->add_option("--max-speed-rad-s", (*limits)[0],
                                       "--plan: the sweep's fastest plateau [rad/s]")
                           ->check(PositiveNumber());
  CLI::Option* torque =
      cmd->add_option("--max-torque-nm", (*limits)[1],
                      "the presliding peak torque [N·m] (steps at half of it), below the\n"
                      "joint's break-away: caps the presliding experiment that runs, or the --plan")
          ->check(PositiveNumber());
  CLI::Option* duration =
      cmd->add_option("--duration-s", (*limits)[2], "--plan: bound on each experiment's length [s]")
          ->check(PositiveNumber());
  list.push_back({cmd, [options, limits, speed, torque, duration](spdlog::logger& log) {
                    if (speed->count() > 0) options->max_speed_rad_s = (*limits)[0];
                    if (torque->count() > 0) options->max_torque_nm = (*limits)[1];
                    if (duration->count() > 0) options->duration_s = (*limits)[2];
                    RunExcite(*options, log);
                    return kExitOk;
                  }});
}

void AddFitCommand(CLI::App& app, SubcommandList& list) {
  auto options = std::make_shared<FitCommandOptions>();
  auto inertia = std::make_shared<double>(0.0);
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Fit a friction model to recorded lane CSVs, or to a drive's own logs (--columns,\n"
      "--units), with Ceres and write fitted.yaml (only if the fit is usable); optionally the\n"
      "figures (--plots) and a digital twin (--joint-out). Static models use the velocity\n"
      "sweep; lugre also needs presliding or trajectory data for sigma0, sigma1.\n"
      "Examples:\n"
      "  stiction fit --data out/id/velocity_sweep.csv --data out/id/presliding.csv \\\n"
      "               --model lugre --out out/id/fitted.yaml\n"
      "  stiction fit --data out/id/velocity_sweep.csv --data out/id/presliding.csv \\\n"
      "               --data out/id/trajectory.csv --refine-static --model lugre --out "
      "out/id/all.yaml\n"
      "  stiction fit --data sweep.csv --data presliding.csv --columns "
      "time=t,position=pos,torque=tau "
      "\\\n"
      "               --units position=deg,torque=mNm,time=ms --model lugre --out fitted.yaml");
  cmd->add_option("--data", options->data_files,
                  "lane CSV file, or drive log with --columns (repeatable)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", options->model,
                  "coulomb-viscous | stribeck | lugre, or several (e.g. coulomb-viscous,stribeck,"
                  "lugre):\neach is fitted, a table compares them and the recommended one is "
                  "written")
      ->capture_default_str();
  cmd->add_option("--out", options->out_file, "fitted YAML to write")->required();
  cmd->add_option("--huber-scale-nm", options->huber_scale_nm,
                  "Huber loss on the sweep residuals with this scale [N·m]; 0 = least squares")
      ->capture_default_str();
  CLI::Option* inertia_option = cmd->add_option(
      "--inertia-kg-m2", *inertia, "known inertia, held fixed in the lugre fit (default: fitted)");
  cmd->add_option("--viscous-nm-s-rad", options->viscous_nm_s_rad,
                  "the joint's viscous C outside friction, held (it and sigma2 both multiply\n"
                  "the velocity: no data separates them; with 0, sigma2 is sigma2 + C)")
      ->check(NonNegativeFiniteNumber())
      ->capture_default_str();
  auto joint_terms = std::make_shared<std::array<double, 3>>();
  CLI::Option* stiffness_option =
      cmd->add_option("--stiffness-nm-rad", (*joint_terms)[0],
                      "known stiffness K, held (default: fitted from the sweep)")
          ->check(NonNegativeFiniteNumber());
  CLI::Option* gravity_option = cmd->add_option("--gravity-nm", (*joint_terms)[1],
                                                "known gravity G (G·sin θ), held (default: fitted)")
                                    ->check(FiniteNumber());
  CLI::Option* load_option = cmd->add_option("--load-nm", (*joint_terms)[2],
                                             "known constant load torque L, held (default: fitted)")
                                 ->check(FiniteNumber());
  cmd->add_option("--max-iterations", options->max_iterations, "Ceres iterations per stage")
      ->capture_default_str();
  cmd->add_option("--trajectory-observer-hz", options->trajectory_observer_hz,
                  "trajectory runs enter the lugre fit as prediction error through an\n"
                  "output-injection observer: one solve per bandwidth [Hz], each from the last\n"
                  "one's estimate (e.g. 100,20); 0 = pure simulation error")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--substeps", options->simulation_substeps,
                  "lugre: implicit sub-steps n per sample when the fit simulates a run (and 2n\n"
                  "for the extrapolation); 0 = for the data's rate (sub-steps <= 50 us)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_flag("--no-extrapolation", options->no_extrapolation,
                "lugre: simulate once in n sub-steps instead of extrapolating 2x(2n) - x(n) to\n"
                "the continuous-time joint (Richardson)");
  cmd->add_option("--columns", options->columns,
                  "the data are drive logs with these columns:\n"
                  "time=NAME,position=NAME,torque=NAME[,velocity=NAME] (other columns ignored)");
  cmd->add_option("--units", options->units,
                  "units of the drive log's columns (default SI): position=rad|deg|counts:N,\n"
                  "torque=Nm|mNm|rated:X (per-mille of X N·m), time=s|ms,\n"
                  "velocity=rad/s|deg/s|rpm|counts:N/s (default: position unit per second)");
  cmd->add_option("--experiment", options->experiment,
                  "what the drive logs hold: sweep | presliding | trajectory | auto (detected)")
      ->check(CLI::IsMember({"sweep", "velocity-sweep", "presliding", "trajectory", "auto"}))
      ->capture_default_str();
  cmd->add_option("--plots", options->plots_dir,
                  "write the fit's figures here (gnuplot PNGs, their scripts and data): the\n"
                  "static map, measured vs simulated runs, parameters with 95 % intervals");
  cmd->add_option("--joint-out", options->joint_out,
                  "write the digital twin here: a joint file (fitted inertia, friction, stiffness\n"
                  "and gravity, the viscous C and --torque-limit-nm given, the encoder resolution\n"
                  "seen in the logs)");
  auto torque_limit = std::make_shared<double>(0.0);
  CLI::Option* torque_limit_option = cmd->add_option("--torque-limit-nm", *torque_limit,
                                                     "the drive's torque limit, for --joint-out")
                                         ->check(PositiveNumber());
  cmd->add_flag("--refine-static", options->refine_static,
                "lugre: fit all seven parameters (Fc, Fs, vs, sigma2 too) in the dynamic stage,\n"
                "from the sweep's estimate; give presliding and trajectory data together");
  list.push_back(
      {cmd, [options, inertia, inertia_option, torque_limit, torque_limit_option, joint_terms,
             stiffness_option, gravity_option, load_option](spdlog::logger& log) {
         if (inertia_option->count() > 0) options->inertia_kg_m2 = *inertia;
         if (stiffness_option->count() > 0) options->stiffness_nm_rad = (*joint_terms)[0];
         if (gravity_option->count() > 0) options->gravity_nm = (*joint_terms)[1];
         if (load_option->count() > 0) options->load_nm = (*joint_terms)[2];
         if (torque_limit_option->count() > 0) options->torque_limit_nm = *torque_limit;
         return RunFit(*options, log);
       }});
}

}  // namespace stiction::cli
