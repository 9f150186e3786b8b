// `stiction tune`: a lane's gains tuned in process on the scenario's joint
// (identification::TuneLane), written as a compensator file marked tuned.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "stiction/cli/field_flags.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/tune.h"

namespace stiction::cli {

namespace {

// The fields of identification::TuneOptions that `stiction tune` sets by flag.
constexpr FieldFlag kTuneFlags[] = {
    {"max_torque_ratio", "--max-torque-ratio"},
    {"min_gain_margin", "--min-gain-margin"},
    {"command_delay_periods", "--command-delay-periods"},
    {"max_evaluations", "--max-evaluations"},
    {"duration_s", "--duration"},
};

struct TuneCommandOptions {
  std::string scenario_file;
  std::string lane;
  std::string out_file;
  std::string objective{"peak"};
  double max_torque_ratio{1.5};
  double min_gain_margin{2.0};
  int command_delay_periods{0};
  std::uint64_t seed{0};
  bool seed_given{false};
  int max_evaluations{120};
  double duration_s{0.0};
  std::string fit_dir;
};

// "Λ = 17.35, kv = 18.05, ...".
std::string Gains(const std::vector<identification::TunedGain>& gains,
                  const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < gains.size() && i < values.size(); ++i) {
    out += (i == 0 ? "" : ", ") + gains[i].symbol + " = " + FormatGeneral(values[i]);
  }
  return out;
}

// The command that makes this file again (every option that shapes it).
std::string CommandLine(const TuneCommandOptions& o, std::uint64_t seed) {
  std::string out =
      "stiction tune --scenario " + o.scenario_file + " --lane " + o.lane + " --out " + o.out_file +
      " --objective " + o.objective + " --max-torque-ratio " + FormatGeneral(o.max_torque_ratio) +
      " --min-gain-margin " + FormatGeneral(o.min_gain_margin) + " --seed " + std::to_string(seed) +
      " --max-evaluations " + std::to_string(o.max_evaluations);
  if (o.command_delay_periods != 0) {
    out += " --command-delay-periods " + std::to_string(o.command_delay_periods);
  }
  if (o.duration_s != 0.0) out += " --duration " + FormatGeneral(o.duration_s);
  if (!o.fit_dir.empty()) out += " --fit-dir " + o.fit_dir;
  return out;
}

std::string Figures(const identification::TuneEvaluation& e, double pd_objective) {
  return FormatScientific(e.objective_rad) + " rad (" +
         FormatFixed(pd_objective / e.objective_rad, 1) + "× better than pd), peak torque " +
         FormatFixed(e.torque_ratio, 2) + "× pd's, gain margin " + FormatFixed(e.gain_margin, 2);
}

std::string TunedFileText(const TuneCommandOptions& o, std::uint64_t seed,
                          const core::ScenarioParams& scenario,
                          const identification::TuneResult& r) {
  const char* objective = o.objective == "peak" ? "peak error" : "RMS error";
  const std::string directory = std::filesystem::path(o.out_file).parent_path().string();
  std::string out;
  out += "# Tuned by `stiction tune` for lane '" + o.lane + "' of scenario " + scenario.name +
         " (" + o.scenario_file +
         "),\n# on its joint, in process. NOT a shipped or the paper's "
         "configuration: reports show this lane as tuned.\n";
  out += "# Made by: " + CommandLine(o, seed) + "\n";
  out += "# Objective: the " + std::string(objective) +
         " of θd − θ over the steady-state window (from " +
         FormatGeneral(scenario.SteadyStateFrom()) + " s; runs of " +
         FormatGeneral(o.duration_s != 0.0 ? o.duration_s : scenario.duration_s) + " s).\n";
  out += "#   tuned:      " + Figures(r.best, r.pd_objective_rad) + "\n";
  out += "#   as shipped: " + Figures(r.shipped, r.pd_objective_rad) + "\n";
  out += "#   pd lane '" + r.pd_lane + "': " + FormatScientific(r.pd_objective_rad) +
         " rad, peak torque " + FormatFixed(r.pd.peak_torque_nm, 3) + " N·m\n";
  out += "# Constraints: peak torque ≤ " + FormatGeneral(o.max_torque_ratio) +
         " × the pd lane's (tuned: " + FormatFixed(r.best.metrics.peak_torque_nm, 3) +
         " N·m = " + FormatFixed(r.best.torque_ratio, 3) + "×);\n# discrete gain margin ≥ " +
         FormatGeneral(o.min_gain_margin) + " (tuned: " + FormatFixed(r.best.gain_margin, 3) +
         "): the factor on kv to the stability edge of the sampled loop\n"
         "# τ = kv(ė + Λe) on the inertia, ė by backward difference (and its filter), "
         "zero-order hold" +
         (o.command_delay_periods == 0
              ? std::string()
              : ", the torque applied " + std::to_string(o.command_delay_periods) +
                    " period(s) after its state") +
         "\n# (README, `stiction tune`). kv's upper bound is cut to "
         "kv_edge(Λ, f_ė)/margin at each point.\n";
  out += "# Search: NLopt BOBYQA, " + std::to_string(r.history.size()) + " simulations (" +
         std::to_string(r.simulations) +
         " with the pd lane and the lane as "
         "shipped), stopped: " +
         r.stop_reason + ".\n";
  out += "# Gains [bounds]: shipped -> tuned\n";
  for (std::size_t i = 0; i < r.gains.size(); ++i) {
    const identification::TunedGain& g = r.gains[i];
    out += "#   " + g.symbol + " (" + g.key + ") [" + FormatGeneral(g.lower) + ", " +
           FormatGeneral(g.upper) + (g.log_scale ? ", log" : "") +
           "]: " + FormatGeneral(g.shipped) + " -> " + FormatGeneral(r.best.gains[i]) + "\n";
  }
  const int batch = identification::TuneOptions{}.evaluations_per_batch;  // as the log's
  out +=
      "# History: the best feasible point after each " + std::to_string(batch) + " simulations\n";
  const identification::TuneEvaluation* best = nullptr;
  for (const identification::TuneEvaluation& e : r.history) {
    if (e.feasible && (best == nullptr || e.merit < best->merit)) best = &e;
    if (e.index % batch == 0 || e.index == static_cast<int>(r.history.size())) {
      out += "#   " + std::to_string(e.index) + ": ";
      out += best == nullptr
                 ? std::string("none feasible yet")
                 : FormatScientific(best->objective_rad) + " rad, torque " +
                       FormatFixed(best->torque_ratio, 2) + "×, margin " +
                       FormatFixed(best->gain_margin, 2) + "; " + Gains(r.gains, best->gains);
      out += "\n";
    }
  }
  return out + config::CompensatorYaml(r.tuned, directory);
}

int RunTune(const TuneCommandOptions& o, spdlog::logger& log) {
  const config::ConfigOptions config = ConfigOptionsFor(o.fit_dir);
  // A lane whose fit is missing is left out (with a warning) unless it is the
  // lane to tune.
  std::vector<config::LeftOutLane> left_out;
  const core::ScenarioParams scenario =
      config::LoadScenarioFile(o.scenario_file, config, &left_out);
  for (const config::LeftOutLane& lane : left_out) {
    if (lane.lane == o.lane) throw lane.error;
    log.warn("{}: lane '{}' left out: {}; {}", scenario.name, lane.lane, lane.error.what(),
             MissingFitHint(lane.error));
  }
  identification::TuneOptions options;
  options.objective = o.objective == "peak" ? identification::TuneObjective::kPeakError
                                            : identification::TuneObjective::kRmsError;
  options.max_torque_ratio = o.max_torque_ratio;
  options.min_gain_margin = o.min_gain_margin;
  options.command_delay_periods = o.command_delay_periods;
  options.max_evaluations = o.max_evaluations;
  options.seed = o.seed_given ? o.seed : scenario.seed;
  options.duration_s = o.duration_s;
  // Bad input before any output.
  WithFlagNames(kTuneFlags, [&] { identification::CheckTuneRequest(scenario, o.lane, options); });
  const std::string out_dir = std::filesystem::path(o.out_file).parent_path().string();
  RequireWritableDirectory(out_dir, "--out");

  log.info(
      "tune: lane '{}' of scenario {}, {} error, peak torque <= {} x pd's, gain margin "
      ">= {} (command delay {} period(s)), up to {} simulations",
      o.lane, scenario.name, o.objective, FormatGeneral(o.max_torque_ratio),
      FormatGeneral(o.min_gain_margin), o.command_delay_periods, o.max_evaluations);
  const auto start = std::chrono::steady_clock::now();
  const identification::TuneResult result = identification::TuneLane(
      scenario, o.lane, options, [&](const identification::TuneProgress& p) {
        const double wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (p.best == nullptr) {
          log.info("tune: {}/{} simulations ({:.1f} s): no feasible point yet", p.evaluations,
                   p.max_evaluations, wall_s);
          return;
        }
        log.info(
            "tune: {}/{} simulations ({:.1f} s): best {} {} rad, peak torque {}x pd's, "
            "gain margin {}; {}",
            p.evaluations, p.max_evaluations, wall_s, o.objective,
            FormatScientific(p.best->objective_rad), FormatFixed(p.best->torque_ratio, 2),
            FormatFixed(p.best->gain_margin, 2), Gains(*p.gains, p.best->gains));
      });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomically(o.out_file, TunedFileText(o, options.seed, scenario, result));
  std::printf(
      "tuned lane '%s' (%s): %s %s rad (pd %s rad, %.1fx better; as shipped %s rad), "
      "peak torque %.2fx pd's, gain margin %.2f\n  %s\n",
      o.lane.c_str(), result.tuned.type.c_str(), o.objective.c_str(),
      FormatScientific(result.best.objective_rad).c_str(),
      FormatScientific(result.pd_objective_rad).c_str(),
      result.pd_objective_rad / result.best.objective_rad,
      FormatScientific(result.shipped.objective_rad).c_str(), result.best.torque_ratio,
      result.best.gain_margin, Gains(result.gains, result.best.gains).c_str());
  std::fflush(stdout);
  log.info("tune: {} simulations in {:.1f} s wall ({}); wrote {}", result.simulations, wall_s,
           result.stop_reason, o.out_file);
  return kExitOk;
}

}  // namespace

void AddTuneCommand(CLI::App& app, SubcommandList& list) {
  auto options = std::make_shared<TuneCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "tune a lane's gains on the scenario's joint (NLopt BOBYQA on in-process closed-loop "
      "runs) and write them as a compensator file marked tuned");
  cmd->add_option("--scenario", options->scenario_file, "scenario YAML")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--lane", options->lane, "the lane to tune (a pd, srwnn or model lane)")
      ->required();
  cmd->add_option("--out", options->out_file, "tuned compensator YAML to write")->required();
  cmd->add_option("--objective", options->objective,
                  "error figure over the steady-state window: peak | rms")
      ->check(CLI::IsMember({"peak", "rms"}))
      ->capture_default_str();
  cmd->add_option("--max-torque-ratio", options->max_torque_ratio,
                  "peak torque <= this x the pd lane's (as shipped)")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--min-gain-margin", options->min_gain_margin,
                  "discrete loop gain margin (factor on kv to the stability edge) >= this, >= 1")
      ->check(CLI::Range(1.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--command-delay-periods", options->command_delay_periods,
                  "servo periods between a state and the torque answering it, in the gain "
                  "margin (0: in process and lockstep; 1: the ROS 2 interface, or real time on a "
                  "loaded host)")
      ->check(CLI::Range(0, identification::kMaxCommandDelayPeriods))
      ->capture_default_str();
  cmd->add_option("--seed", options->seed,
                  "the joint's noise seed tuned on, and NLopt's (default: the scenario's)");
  cmd->add_option("--max-evaluations", options->max_evaluations,
                  "closed-loop simulations of the search")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--duration", options->duration_s,
                  "simulate S seconds instead of the scenario's duration_s (> the steady-state "
                  "window's start)")
      ->check(PositiveNumber());
  AddFitDirOption(*cmd, options->fit_dir);
  list.push_back({cmd, [options, cmd](spdlog::logger& log) {
                    options->seed_given = cmd->count("--seed") > 0;
                    return RunTune(*options, log);
                  }});
}

}  // namespace stiction::cli
