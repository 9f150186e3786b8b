#pragma once

// Import of a foreign drive log (a PMAC/EtherCAT gathering buffer, a ros2
// topic dump, a scope export): a CSV with its own column names and units,
// possibly an irregular sample time and no setpoint columns, turned into the
// Recording the fits consume (SI units, a uniform or near-uniform grid, and
// setpoint columns that say what experiment the run is; see RecordingKind).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

namespace stiction::identification {

/// Which log column holds which signal (`--columns time=t,position=pos,
/// torque=tau[,velocity=vel]`). Other columns of the file are ignored (they
/// may hold anything, text included).
struct DriveLogColumns {
  std::string time;
  std::string position;
  std::string torque;
  std::string velocity;  // empty: velocity from position (see ImportDriveLog)
};

/// The units of the columns, as factors to SI (`--units position=deg,
/// torque=mNm,time=ms`): a logged value x is x·factor in rad, N·m, s, rad/s.
struct DriveLogUnits {
  double position_rad{1.0};  // rad: 1, deg: π/180, counts:N: 2π/N
  double torque_nm{1.0};     // Nm: 1, mNm: 1e-3, rated:X: X/1000 (per-mille of X N·m)
  double time_s{1.0};        // s: 1, ms: 1e-3
  /// The velocity column's factor to rad/s; unset: the position unit per
  /// second (deg/s for position=deg).
  std::optional<double> velocity_rad_s;
  /// As given, for messages ("position=deg").
  std::string position_text{"rad"};
  std::string torque_text{"Nm"};
  std::string time_text{"s"};
  std::string velocity_text;
};

/// What the run was (DriveLogOptions::experiment): sweep, presliding,
/// trajectory, or auto (detected from the signals).
enum class ExperimentHint { kAuto, kSweep, kPresliding, kTrajectory };

/// Parses the `--columns` value. Keys time, position and torque are required,
/// velocity is optional. Throws core::ValidationError (key "columns", message
/// "columns ...: ...") on an unknown or repeated key, a missing `=` or an
/// empty name.
DriveLogColumns ParseDriveLogColumns(const std::string& spec);
/// Parses the `--units` value (keys position, torque, time, velocity; each
/// optional, SI by default). Units: position rad | deg | counts:N (N counts per
/// revolution); torque Nm | mNm | rated:X (per-mille of a rated torque X
/// N·m); time s | ms; velocity rad/s | deg/s | rpm | counts:N/s. Throws
/// core::ValidationError (key "units") naming the key and the accepted units.
DriveLogUnits ParseDriveLogUnits(const std::string& spec);
/// "sweep" (or "velocity-sweep", as `excite` names it), "presliding",
/// "trajectory" or "auto"; throws core::ValidationError (key "experiment").
ExperimentHint ParseExperimentHint(const std::string& name);

struct DriveLogOptions {
  DriveLogColumns columns;
  DriveLogUnits units;
  ExperimentHint experiment{ExperimentHint::kAuto};
  /// Sample periods further than this fraction from their median make the
  /// log irregular: it is then resampled to a uniform grid at the median.
  double jitter_tolerance{0.01};
  /// A period longer than this many median periods is a hole in the log: an
  /// error, never interpolated over.
  double max_gap_periods{10.0};
  /// Plausibility bounds of a joint's signals (after unit conversion). A
  /// log beyond them almost always carries a wrong unit (degrees declared as
  /// rad, counts as deg, mN·m as N·m, ms as s).
  double max_plausible_speed_rad_s{20.0};  // ≈ 190 rpm at the joint
  double max_plausible_torque_nm{500.0};
  double min_plausible_rate_hz{100.0};
  double max_plausible_rate_hz{100000.0};
  /// Presliding (auto): the whole run stays within this position range [rad].
  double presliding_range_rad{0.01};
  /// Zero-phase differentiator half-width [s] (velocity from position).
  double differentiator_half_width_s{0.005};
  /// Sweep plateaus: at least this long [s] and this many samples, the
  /// velocity within relative_tolerance·|v| + the noise floor of v (3 × 1.4826
  /// × the median of its nonzero sample-to-sample changes: one velocity
  /// quantum for a quantised encoder).
  double min_plateau_s{0.2};
  /// Half-width of the differentiator the plateaus are looked for in, when
  /// the velocity comes from the position [s].
  double plateau_half_width_s{0.025};
  std::size_t min_plateau_samples{200};
  double plateau_relative_tolerance{0.02};
  std::size_t min_samples{10};
};

/// The log as the fits read it, and what was done to it.
struct DriveLogImport {
  /// time_s, measured_position_rad and applied_torque_nm from the log (SI,
  /// resampled if irregular). The setpoint columns are synthesised so that
  /// ClassifyRecording and ExtractSweepPoints see the experiment:
  ///  - presliding: θd = θ̇d = θ̈d = 0;
  ///  - sweep: on each detected plateau θ̇d = the plateau's speed (the slope
  ///    of a line through θm over the plateau's last half), θ̈d = 0; between
  ///    plateaus θ̇d = v, θ̈d = the derivative of v (never exactly 0);
  ///  - trajectory: θd = θm, θ̇d = v, θ̈d = dv/dt.
  ///  Here v is the velocity column or the differentiated position.
  Recording recording;
  RecordingKind kind{RecordingKind::kTrajectory};
  bool detected{false};              // kind from the data (--experiment auto)
  std::size_t rows{0};               // data rows in the file
  double sample_period_s{0.0};       // median [s]
  double max_period_deviation{0.0};  // max |Δt − median| / median
  bool resampled{false};
  std::size_t plateaus{0};  // sweep plateaus detected
  bool velocity_from_position{true};
  /// Encoder resolution: N of counts:N, or estimated from the position steps
  /// of the log (every step a whole multiple of one quantum q, 2π/q then
  /// snapped to a power of two or a multiple of 1000 within 0.05 %); 0 when
  /// the positions are not quantised (or too few steps to tell).
  long counts_per_rev{0};
  /// One line each, for the user: units, resampling, differentiator, the
  /// experiment assumed and why.
  std::vector<std::string> notes;
};

/// Reads and converts a drive log. The CSV has a header row of column names
/// (cells trimmed of spaces and quotes), then one row per sample; separator
/// ',' (or ';' or a tab when the header has no comma).
///
/// Velocity, when no column is given: the central difference
///   v_k = (θ_{k+w} − θ_{k−w}) / (t_{k+w} − t_{k−w}),  w = round(half_width/Ts)
/// (one-sided at the ends) — a symmetric FIR, so zero phase: it delays
/// nothing, and it averages the encoder noise over 2w samples.
///
/// Irregular time (see jitter_tolerance): resampled to the uniform grid
/// t_j = t_0 + j·Ts, Ts the median period. Position and a velocity column are
/// interpolated linearly; torque, which the log holds over each of its
/// periods (zero-order hold, the Recording's convention), is averaged over
/// each new period, so the impulse ∫τ dt — what moves the joint — is kept.
///
/// Throws core::ConfigError with one line "FILE:LINE: column 'NAME': ..."
/// (LINE 1-based, the header is line 1) when: a named column is missing; a
/// used cell is missing, empty, not a number or not finite; time does not
/// increase strictly; a period exceeds max_gap_periods medians (a hole);
/// the torque column is constant; the sample rate, the
/// speed or the torque is implausible for the declared units; a velocity
/// column disagrees with the derivative of the position by more than a factor
/// 1.5 (RMS); experiment kSweep finds fewer than 3 plateaus; there are fewer
/// than min_samples rows. Where the data disagrees with an option (a column
/// `columns` names is missing, the `experiment` given or detected does not
/// fit the signals) it is a core::ValidationError whose key() is that field,
/// and the message names it.
DriveLogImport ImportDriveLog(const std::string& path, const DriveLogOptions& options);

/// The encoder counts per revolution of positions [rad] that move in whole
/// multiples of one quantum (DriveLogImport::counts_per_rev); 0 if they do
/// not, or fewer than 100 of their steps are nonzero.
long EstimateCountsPerRev(const std::vector<double>& position_rad);

/// The zero-phase central-difference derivative of `x` over `t` (above).
std::vector<double> ZeroPhaseDerivative(const std::vector<double>& t, const std::vector<double>& x,
                                        std::size_t half_width);

}  // namespace stiction::identification
