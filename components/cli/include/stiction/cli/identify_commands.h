#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stiction/cli/transport.h"
#include "stiction/identification/fit.h"

namespace stiction::cli {

struct ExciteOptions {
  std::string experiment{"all"};  // velocity-sweep | presliding | trajectory | all
  /// The experiment scenarios (velocity_sweep.yaml, presliding.yaml,
  /// trajectory.yaml); empty: config/scenarios/identification.
  std::string experiments_dir;
  std::string joint_file;  // replaces the scenarios' joint; empty: theirs
  std::string out_dir{"out/identification"};
  std::uint64_t seed{1};
  Transport transport{Transport::kInProcess};  // not dds-realtime
  std::uint32_t domain_id{0};
  double timeout_s{0.0};  // bound per DDS run [s wall]; 0: derived from the duration
  std::string fit_dir;    // --fit-dir, for experiment scenarios whose lanes name fits
  /// --plan: write the experiments for a real drive instead of running them
  /// (identification/excitation_plan.h), within these limits.
  bool plan{false};
  std::optional<double> max_speed_rad_s;
  std::optional<double> max_torque_nm;
  std::optional<double> duration_s;
};

/// `stiction excite`: runs the identification experiment(s) — the scenarios
/// in experiments_dir — on the joint and writes DIR/velocity_sweep.csv,
/// DIR/presliding.csv and/or DIR/trajectory.csv (lane CSV format). In process,
/// or over DDS (dds-lockstep: a recorder, a joint and a controller process on
/// config/qos/identification.xml, the CSV rebuilt from what the recorder saw
/// on the wire; DIR/scenarios/ holds the scenario files that ran, DIR/dds/ the
/// runs' logs and recordings). Prints one line per file.
/// With `plan`: runs nothing, writes DIR/velocity_sweep_reference.csv,
/// DIR/presliding_torque.csv and DIR/README.txt (what to play on a real drive
/// and what to record), the shipped experiments met to the limits.
/// Without `plan`, max_torque_nm caps the presliding run's peak torque
/// (identification::CapPreslidingTorque; max_speed_rad_s and duration_s are
/// errors), and on a joint_file other than the experiments' own the velocity
/// sweep's PD loop is sized for that joint's inertia
/// (identification::SweepLoopForInertia): both are printed, and over DDS the
/// scenario file that runs carries the compensator as run.
/// Throws core::ConfigError for bad input, std::runtime_error when a run fails.
void RunExcite(const ExciteOptions& options, spdlog::logger& log);

struct FitCommandOptions {
  std::vector<std::string> data_files;
  std::string model{"lugre"};  // coulomb-viscous | stribeck | lugre
  std::string out_file{"fitted.yaml"};
  double huber_scale_nm{0.0};
  std::optional<double> inertia_kg_m2;
  /// The joint's terms outside friction: given ones are held, the others
  /// fitted (identification::FitOptions::known_stiffness_nm_rad, ...). C is
  /// always given (default 0; it and sigma2 are not separable).
  double viscous_nm_s_rad{0.0};
  std::optional<double> stiffness_nm_rad;
  std::optional<double> gravity_nm;
  std::optional<double> load_nm;
  int max_iterations{200};
  /// Output-injection observer schedule of the trajectory runs [Hz]; 0 = pure
  /// simulation error (identification::FitOptions::trajectory_observer_hz).
  std::vector<double> trajectory_observer_hz{identification::FitOptions{}.trajectory_observer_hz};
  /// lugre: fit all seven parameters in the dynamic stage
  /// (identification::FitOptions::refine_static_in_dynamic_stage).
  bool refine_static{false};
  /// Implicit sub-steps per sample in the simulation/prediction-error fit
  /// (identification::FitOptions::simulation_substeps).
  int simulation_substeps{identification::FitOptions{}.simulation_substeps};
  /// Simulate once instead of the Richardson extrapolation
  /// (identification::FitOptions::richardson_extrapolation).
  bool no_extrapolation{false};
  /// Foreign drive logs (identification/drive_log.h): `--columns` maps the
  /// log's columns (time=t,position=pos,torque=tau[,velocity=vel]); empty:
  /// the files are lane CSVs. `--units` and `--experiment` apply to every
  /// drive log.
  std::string columns;
  std::string units;
  std::string experiment{"auto"};  // sweep | presliding | trajectory | auto
  /// Non-empty: the fit's figures (cli/fit_plots.h) go here, after out_file.
  std::string plots_dir;
  /// Non-empty: the digital twin (identification/twin.h) goes here, with this
  /// torque limit (required with it) and the encoder resolution the drive
  /// logs show.
  std::string joint_out;
  std::optional<double> torque_limit_nm;
};

/// `stiction fit`: reads the CSVs strictly (core::ConfigError naming file, row
/// and column on bad data) — lane CSVs, or drive logs when `columns` is set,
/// printing per log the units, the sample time (resampled if irregular), the
/// velocity's source and the experiment assumed — fits, logs one line per Ceres iteration, prints
/// the summary table and writes `out_file` atomically — only when the fit is usable. Returns
/// kExitOk, or kExitRuntime (nothing written) for an unusable fit.
int RunFit(const FitCommandOptions& options, spdlog::logger& log);

}  // namespace stiction::cli
