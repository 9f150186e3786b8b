// Drive logs in foreign formats, made from the nominal joint by stiction's own
// simulator and written as a servo engineer's drive would write them
// (degrees, encoder counts, mN·m, per-mille of rated torque, ms time, jittered
// sampling, extra columns, columns in another order): the import and the fit
// recover the joint within the nominal fit's tolerances, and each bad log
// fails with one line naming file, row and column.
#include "stiction/identification/drive_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;
constexpr double kPi = 3.14159265358979323846;

// A shorter sweep than the shipped one: the plateaus below ~0.01 rad/s
// stick-slip under the sweep's loop and the fit leaves them out anyway.
VelocitySweepParams ShortSweep(double servo_period_s) {
  VelocitySweepParams p;
  p.profile.min_speed_rad_s = 3e-3;
  p.servo_period_s = servo_period_s;
  return p;
}

struct Runs {
  std::vector<core::LaneSample> sweep;
  std::vector<core::LaneSample> presliding;
  std::vector<core::LaneSample> trajectory;  // only with_trajectory
};

Runs Simulate(const core::JointParams& joint, double servo_period_s, bool with_trajectory) {
  Runs runs;
  if (with_trajectory) {
    // The paper's sine under the PD loop, two periods.
    TrajectoryExperimentParams trajectory;
    trajectory.servo_period_s = servo_period_s;
    trajectory.duration_s = 12.0;
    RunTrajectoryExperiment(joint, trajectory, 1,
                            [&](const core::LaneSample& s) { runs.trajectory.push_back(s); });
  }
  RunVelocitySweep(joint, ShortSweep(servo_period_s), 1,
                   [&](const core::LaneSample& s) { runs.sweep.push_back(s); });
  PreslidingParams presliding;
  presliding.servo_period_s = servo_period_s;
  RunPresliding(joint, presliding, 1,
                [&](const core::LaneSample& s) { runs.presliding.push_back(s); });
  return runs;
}

// How a drive writes its log. Each column: a header name and the cell of a
// sample.
struct LogColumn {
  std::string name;
  std::function<std::string(const core::LaneSample&)> cell;
};

std::string Number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// Writes `samples` (every `stride`-th one, or at jittered strides when
// jitter_seed != 0: 4, 5 or 6 samples apart at random) in the given columns.
void WriteLog(const std::string& path, const std::vector<core::LaneSample>& samples,
              const std::vector<LogColumn>& columns, std::size_t stride,
              std::uint32_t jitter_seed = 0) {
  std::ofstream out(path);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c].name;
  out << "\n";
  std::mt19937 random(jitter_seed);
  std::uniform_int_distribution<int> step(4, 6);
  for (std::size_t k = 0; k < samples.size();
       k += jitter_seed != 0 ? static_cast<std::size_t>(step(random)) : stride) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      out << (c ? "," : "") << columns[c].cell(samples[k]);
    }
    out << "\n";
  }
}

// The scope export: ms time, degrees, mN·m, columns reordered, extra columns
// (one of them text), no velocity; 2 kHz with jitter (the 10 kHz simulation
// sampled 0.4, 0.5 or 0.6 ms apart).
const std::vector<LogColumn> kScopeColumns = {
    {"status", [](const core::LaneSample&) { return std::string("OK"); }},
    {"tau_mNm", [](const core::LaneSample& s) { return Number(1e3 * s.applied_torque_nm); }},
    {"cmd_mNm", [](const core::LaneSample& s) { return Number(1e3 * s.commanded_torque_nm); }},
    {"pos_deg",
     [](const core::LaneSample& s) { return Number(s.measured_position_rad * 180.0 / kPi); }},
    {"t_ms", [](const core::LaneSample& s) { return Number(1e3 * s.time_s); }},
};

// The gathering buffer: encoder counts (2^20 per revolution), the drive's
// velocity in counts/s, torque in integer per-mille of a 2 N·m rated torque,
// regular 2 kHz, seconds.
constexpr double kCountsPerRev = 1048576.0;
constexpr double kRatedNm = 2.0;
const std::vector<LogColumn> kBufferColumns = {
    {"Time", [](const core::LaneSample& s) { return Number(s.time_s); }},
    {"ActPos",
     [](const core::LaneSample& s) {
       return Number(std::round(s.measured_position_rad / (2.0 * kPi) * kCountsPerRev));
     }},
    {"ActVel",
     [](const core::LaneSample& s) {
       return Number(s.velocity_rad_s / (2.0 * kPi) * kCountsPerRev);
     }},
    {"ActTrq",
     [](const core::LaneSample& s) {
       return Number(std::round(1000.0 * s.applied_torque_nm / kRatedNm));
     }},
};

class DriveLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("stiction_drive_log_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    joint_ = new core::JointParams(config::LoadJointFile(kConfig + "/joints/nominal.yaml"));
    const Runs fine = Simulate(*joint_, 1e-4, false);
    WriteLog(File("scope_sweep.csv"), fine.sweep, kScopeColumns, 5, 11);
    WriteLog(File("scope_presliding.csv"), fine.presliding, kScopeColumns, 5, 12);
    const Runs regular = Simulate(*joint_, 5e-4, true);
    // A trajectory in the scope's format, logged at its servo rate (2 kHz,
    // regular): the fit's prediction error holds each logged torque over
    // its sample, as that servo did.
    WriteLog(File("scope_regular_sweep.csv"), regular.sweep, kScopeColumns, 1);
    WriteLog(File("scope_trajectory.csv"), regular.trajectory, kScopeColumns, 1);
    WriteLog(File("buffer_sweep.csv"), regular.sweep, kBufferColumns, 1);
    WriteLog(File("buffer_presliding.csv"), regular.presliding, kBufferColumns, 1);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete joint_;
  }
  static std::string File(const std::string& name) { return (*dir_ / name).string(); }

  static DriveLogOptions Scope() {
    DriveLogOptions o;
    o.columns = ParseDriveLogColumns("time=t_ms,position=pos_deg,torque=tau_mNm");
    o.units = ParseDriveLogUnits("position=deg,torque=mNm,time=ms");
    return o;
  }
  static DriveLogOptions Buffer() {
    DriveLogOptions o;
    o.columns = ParseDriveLogColumns("time=Time,position=ActPos,torque=ActTrq,velocity=ActVel");
    o.units =
        ParseDriveLogUnits("position=counts:1048576,torque=rated:2,velocity=counts:1048576/s");
    return o;
  }

  static std::filesystem::path* dir_;
  static core::JointParams* joint_;
};
std::filesystem::path* DriveLog::dir_ = nullptr;
core::JointParams* DriveLog::joint_ = nullptr;

void ExpectWithin(const FitResult& r, const std::string& name, double truth, double fraction) {
  const ParameterEstimate* p = r.Find(name);
  ASSERT_NE(p, nullptr) << name;
  EXPECT_NEAR(p->estimate, truth, fraction * truth) << name;
}

// Relative tolerances of a LuGre recovery.
struct Tolerances {
  double static_part;  // Fc, Fs, σ2
  double stribeck_velocity;
  double sigma0;
  double sigma1;
  double inertia;
};

void ExpectRecovered(const FitResult& r, const core::JointParams& joint, const Tolerances& tol) {
  const core::FrictionParams& t = joint.friction;
  ExpectWithin(r, "coulomb_nm", t.coulomb_nm, tol.static_part);
  ExpectWithin(r, "static_nm", t.static_nm, tol.static_part);
  ExpectWithin(r, "sigma2_nm_s_rad", t.sigma2_nm_s_rad, tol.static_part);
  ExpectWithin(r, "stribeck_velocity_rad_s", t.stribeck_velocity_rad_s, tol.stribeck_velocity);
  ExpectWithin(r, "sigma0_nm_rad", t.sigma0_nm_rad, tol.sigma0);
  ExpectWithin(r, "sigma1_nm_s_rad", t.sigma1_nm_s_rad, tol.sigma1);
  ExpectWithin(r, "inertia_kg_m2", joint.inertia_kg_m2, tol.inertia);
}

bool HasNote(const DriveLogImport& i, const std::string& text) {
  for (const std::string& note : i.notes) {
    if (note.find(text) != std::string::npos) return true;
  }
  return false;
}

// A bad log: written, imported, and the message compared whole.
std::string ImportError(const std::string& path, const std::string& text,
                        const DriveLogOptions& options) {
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    ImportDriveLog(path, options);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(DriveLog, JitteredScopeExportInDegreesAndMilliNewtonMetresIsResampledAndDetected) {
  const DriveLogImport sweep = ImportDriveLog(File("scope_sweep.csv"), Scope());
  EXPECT_EQ(sweep.kind, RecordingKind::kVelocitySweep);
  EXPECT_TRUE(sweep.detected);
  EXPECT_TRUE(sweep.resampled);
  EXPECT_NEAR(sweep.sample_period_s, 5e-4, 1e-9);
  EXPECT_NEAR(sweep.max_period_deviation, 0.2, 1e-6);
  EXPECT_TRUE(HasNote(sweep, "resampled to a uniform 0.5 ms grid")) << sweep.notes[1];
  EXPECT_TRUE(HasNote(sweep, "zero-phase central difference over ±10 samples"));
  EXPECT_TRUE(HasNote(sweep, "experiment: velocity-sweep (detected:"));
  // Both directions of the 16 speeds from 3e-3 to 1 rad/s: the fast ones at
  // least are plateaus (the slow ones stick-slip).
  EXPECT_GE(sweep.plateaus, 20u);
  const DriveLogImport presliding = ImportDriveLog(File("scope_presliding.csv"), Scope());
  EXPECT_EQ(presliding.kind, RecordingKind::kPresliding);
  EXPECT_TRUE(HasNote(presliding, "experiment: presliding (detected: the position stays within"));
  // The grid keeps the log's times and its first sample's line.
  EXPECT_DOUBLE_EQ(presliding.recording.time_s.front(), 0.0);
  EXPECT_EQ(presliding.recording.line.front(), 2);
}

TEST_F(DriveLog, LuGreFromTheJitteredScopeExportWithinTheNominalTolerances) {
  const FitResult r = FitFriction({ImportDriveLog(File("scope_sweep.csv"), Scope()).recording,
                                   ImportDriveLog(File("scope_presliding.csv"), Scope()).recording},
                                  FitOptions{});
  ASSERT_TRUE(r.usable) << r.failure;
  // The tolerances of FitFriction.RecoversNominalLuGreFromNoiseFreeData.
  ExpectRecovered(r, *joint_, {0.02, 0.05, 0.10, 0.25, 0.05});
}

TEST_F(DriveLog, ATrajectoryLogIsDetectedAndFittedAsPredictionError) {
  const DriveLogImport trajectory = ImportDriveLog(File("scope_trajectory.csv"), Scope());
  EXPECT_EQ(trajectory.kind, RecordingKind::kTrajectory);
  EXPECT_TRUE(HasNote(trajectory, "experiment: trajectory (detected: moves "));
  EXPECT_FALSE(trajectory.resampled);
  // Fitted with the simulator's own discretisation (10 sub-steps per
  // sample): on a noise-free record the prediction-error fit is upset by any
  // mismatch between the record and its simulation, and the continuous-time
  // default integration is one (σ1 7.4, M 0.135 instead of 2 and 0.02; see
  // README, "Identification: excite → fit").
  FitOptions options;
  options.simulation_substeps = 10;
  options.richardson_extrapolation = false;
  const FitResult r = FitFriction(
      {ImportDriveLog(File("scope_regular_sweep.csv"), Scope()).recording, trajectory.recording},
      options);
  ASSERT_TRUE(r.usable) << r.failure;
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_NE(r.stages[1].data.find("trajectories as prediction error"), std::string::npos);
  // The tolerances of FitFriction.WholeTrajectoryRecoversLuGreDynamicsFromNoiseFreeData.
  ExpectRecovered(r, *joint_, {0.02, 0.05, 0.02, 0.02, 0.02});
}

TEST_F(DriveLog, LuGreFromCountsAndPerMilleOfRatedTorqueWithinTheEncoderTolerances) {
  const DriveLogImport sweep = ImportDriveLog(File("buffer_sweep.csv"), Buffer());
  const DriveLogImport presliding = ImportDriveLog(File("buffer_presliding.csv"), Buffer());
  EXPECT_FALSE(sweep.resampled);
  EXPECT_FALSE(sweep.velocity_from_position);
  EXPECT_EQ(sweep.kind, RecordingKind::kVelocitySweep);
  EXPECT_EQ(presliding.kind, RecordingKind::kPresliding);
  const FitResult r = FitFriction({sweep.recording, presliding.recording}, FitOptions{});
  ASSERT_TRUE(r.usable) << r.failure;
  // Counts and integer per-mille quantise both signals: the tolerances of
  // FitFriction.RecoversNominalLuGreThroughAQuantisedNoisyEncoder (σ1 and M
  // as its whole-trajectory twin's).
  ExpectRecovered(r, *joint_, {0.10, 0.10, 0.25, 0.25, 0.10});
}

// Without the velocity column the velocity comes from quantised counts:
// most of its sample-to-sample changes are exactly 0, the others one quantum.
TEST_F(DriveLog, ASweepInRegularlySampledCountsIsFoundWithoutAVelocityColumn) {
  DriveLogOptions options = Buffer();
  options.columns.velocity.clear();
  const DriveLogImport sweep = ImportDriveLog(File("buffer_sweep.csv"), options);
  EXPECT_TRUE(sweep.velocity_from_position);
  EXPECT_EQ(sweep.kind, RecordingKind::kVelocitySweep);
  EXPECT_GE(sweep.plateaus, 20u);
  EXPECT_EQ(sweep.counts_per_rev, 1048576);
}

TEST_F(DriveLog, TheGivenExperimentOverridesDetectionAndASweepNeedsPlateaus) {
  DriveLogOptions options = Scope();
  options.experiment = ExperimentHint::kTrajectory;
  const DriveLogImport i = ImportDriveLog(File("scope_sweep.csv"), options);
  EXPECT_EQ(i.kind, RecordingKind::kTrajectory);
  EXPECT_FALSE(i.detected);
  EXPECT_TRUE(HasNote(i, "experiment: trajectory (as given)"));
  options.experiment = ExperimentHint::kSweep;
  const std::string message = [&] {
    try {
      ImportDriveLog(File("scope_presliding.csv"), options);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  EXPECT_EQ(message.rfind(File("scope_presliding.csv") +
                              ":2: column 'pos_deg': experiment sweep, but the log has ",
                          0),
            0u)
      << message;
  EXPECT_NE(message.find("(a sweep needs at least 3 plateaus covering half of it)"),
            std::string::npos)
      << message;
}

// A short good log: a 1 kHz sine, t [s], pos [rad], tau [N·m].
std::string SineLog(double position_scale = 1.0) {
  std::string text = "t,pos,tau\n";
  for (int k = 0; k < 200; ++k) {
    const double t = 1e-3 * k;
    text += Number(t) + "," + Number(position_scale * 0.1 * std::sin(2.0 * kPi * t)) + "," +
            Number(std::cos(2.0 * kPi * t)) + "\n";
  }
  return text;
}

DriveLogOptions Plain() {
  DriveLogOptions o;
  o.columns = ParseDriveLogColumns("time=t,position=pos,torque=tau");
  return o;
}

TEST_F(DriveLog, BadLogsFailWithOneLineNamingFileRowAndColumn) {
  const std::string f = File("bad.csv");
  EXPECT_EQ(ImportError(f, SineLog(), Plain()).find("(no error)"), 0u);
  EXPECT_EQ(ImportError(f, "time,pos,tau\n0,0,1\n", Plain()),
            f + ":1: column 't': missing column (columns time=t; the header has time, pos, tau)");
  std::string backwards = SineLog();
  backwards.replace(backwards.find("\n0.003,"), 7, "\n0.001,");
  EXPECT_EQ(ImportError(f, backwards, Plain()),
            f + ":5: column 't': 0.001 does not come after the previous row's 0.002 (time must "
                "increase strictly)");
  std::string constant = "t,pos,tau\n";
  for (int k = 0; k < 50; ++k) constant += Number(1e-3 * k) + "," + Number(1e-3 * k) + ",0.25\n";
  EXPECT_EQ(ImportError(f, constant, Plain()),
            f + ":2: column 'tau': the torque is constant (0.25 in all 50 rows): a log with no "
                "excitation identifies nothing");
  std::string text_cell = SineLog();
  text_cell.replace(text_cell.find("\n0.004,") + 7, 1, "x");
  EXPECT_EQ(ImportError(f, text_cell, Plain()).rfind(f + ":6: column 'pos': '", 0), 0u);
  EXPECT_NE(ImportError(f, text_cell, Plain()).find("' is not a number"), std::string::npos);
  // Degrees declared as rad: a 0.1 rad, 1 Hz sine (0.63 rad/s) written in
  // degrees reads as 36 rad/s.
  const std::string degrees = ImportError(f, SineLog(180.0 / kPi), Plain());
  EXPECT_EQ(degrees.rfind(f + ":2: column 'pos': speed ", 0), 0u) << degrees;
  EXPECT_NE(degrees.find("rad/s (position=rad) is implausible for a joint (> 20 rad/s): is the "
                         "unit right (deg declared as rad? counts?)"),
            std::string::npos)
      << degrees;
  // A hole of 20 ms in a 1 kHz log.
  std::string hole = "t,pos,tau\n";
  for (int k = 0; k < 200; ++k) {
    if (k < 50 || k >= 70)
      hole += Number(1e-3 * k) + "," + Number(1e-4 * k) + ",0." + std::to_string(k % 7 + 1) + "\n";
  }
  EXPECT_EQ(ImportError(f, hole, Plain()),
            f + ":52: column 't': a gap of 0.021 s after the previous row (21 × the median "
                "period 0.001 s): a log with holes is not resampled; split it there");
  // mN·m declared as N·m: a 1.2 N·m break-away reads as 1200 N·m.
  std::string milli = "t,pos,tau\n";
  for (int k = 0; k < 50; ++k) {
    milli +=
        Number(1e-3 * k) + "," + Number(1e-3 * k) + "," + Number(k == 20 ? 1200.0 : 850.0) + "\n";
  }
  EXPECT_EQ(ImportError(f, milli, Plain()),
            f + ":22: column 'tau': torque 1200 N·m (torque=Nm) is implausible for a joint (> 500 "
                "N·m): is the unit right (mNm? rated:X?)");
  // Milliseconds declared as seconds: 1 Hz sampling.
  DriveLogOptions ms_as_s = Plain();
  ms_as_s.units = ParseDriveLogUnits("time=s");
  std::string slow = "t,pos,tau\n";
  for (int k = 0; k < 50; ++k) slow += std::to_string(k) + ",0," + Number(k % 3) + "\n";
  EXPECT_EQ(ImportError(f, slow, ms_as_s),
            f + ":3: column 't': median sample period 1 s (1 Hz, time=s) is implausible for a "
                "drive log (100 Hz to 1e+05 Hz): is the time unit right (s? ms?)");
  std::string short_row = SineLog();
  short_row.replace(short_row.find("\n0.01,"),
                    short_row.find('\n', short_row.find("\n0.01,") + 1) - short_row.find("\n0.01,"),
                    "\n0.01,0.2");
  EXPECT_EQ(ImportError(f, short_row, Plain()),
            f + ":12: column 'tau': missing cell (the row has 2 cells, the header 3)");
}

TEST_F(DriveLog, AVelocityColumnInOtherUnitsThanThePositionIsRejected) {
  const std::string f = File("velocity.csv");
  std::string text = "t,pos,vel,tau\n";
  for (int k = 0; k < 500; ++k) {
    const double t = 1e-3 * k;
    // Position in degrees, velocity in rad/s: declared deg and deg/s.
    text += Number(t) + "," + Number(0.5 * t * t * 180.0 / kPi) + "," + Number(t) + "," +
            Number(0.1 + 0.01 * k) + "\n";
  }
  DriveLogOptions o;
  o.columns = ParseDriveLogColumns("time=t,position=pos,torque=tau,velocity=vel");
  o.units = ParseDriveLogUnits("position=deg");
  const std::string message = ImportError(f, text, o);
  EXPECT_EQ(message.rfind(f + ":2: column 'vel': RMS velocity ", 0), 0u) << message;
  EXPECT_NE(message.find("(velocity=deg/s) is 0.0175× that of the position's derivative"),
            std::string::npos)
      << message;
  o.units = ParseDriveLogUnits("position=deg,velocity=rad/s");
  EXPECT_EQ(ImportError(f, text, o), "(no error)");
}

TEST(DriveLogOptions, ColumnAndUnitSpecsAreStrict) {
  const DriveLogUnits u = ParseDriveLogUnits("position=counts:4096,torque=rated:2.5,time=ms");
  EXPECT_DOUBLE_EQ(u.position_rad, 2.0 * kPi / 4096.0);
  EXPECT_DOUBLE_EQ(u.torque_nm, 2.5e-3);
  EXPECT_DOUBLE_EQ(u.time_s, 1e-3);
  EXPECT_DOUBLE_EQ(ParseDriveLogUnits("velocity=rpm").velocity_rad_s.value(), 2.0 * kPi / 60.0);
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message([] { ParseDriveLogUnits("position=grad"); }),
            "units position=grad: must be rad, deg or counts:N (N counts per revolution)");
  EXPECT_EQ(message([] { ParseDriveLogUnits("position=counts:0"); }),
            "units position=counts:0: '0' must be a positive number");
  EXPECT_EQ(message([] { ParseDriveLogUnits("torque=kNm"); }),
            "units torque=kNm: must be Nm, mNm or rated:X (per-mille of a rated torque X N·m)");
  EXPECT_EQ(message([] { ParseDriveLogColumns("time=t,position=p"); }),
            "columns time=t,position=p: missing torque=COLUMN");
  EXPECT_EQ(message([] { ParseDriveLogColumns("time=t,time=u,position=p,torque=q"); }),
            "columns time=t,time=u,position=p,torque=q: 'time' given twice");
  EXPECT_EQ(message([] { ParseDriveLogColumns("time=t,pos=p,torque=q"); }),
            "columns time=t,pos=p,torque=q: unknown key 'pos' (keys: time, position, torque, "
            "velocity)");
  EXPECT_EQ(ParseExperimentHint("velocity-sweep"), ExperimentHint::kSweep);  // as excite says
  EXPECT_EQ(message([] { ParseExperimentHint("step"); }),
            "experiment step must be one of: sweep, presliding, trajectory, auto");
}

TEST(EstimateCountsPerRev, ReadsTheEncoderResolutionOffThePositionStepsOfALog) {
  // 2^18 counts/rev written in degrees with 7 decimals (each value rounded
  // by up to 5e-8°, 0.004 % of a count), moving 0 to 40 counts per sample.
  const double quantum_deg = 360.0 / 262144.0;
  std::vector<double> positions;
  std::vector<double> smooth;
  long count = 0;
  for (int k = 0; k < 2000; ++k) {
    count += (k * 7) % 41;
    char cell[32];
    std::snprintf(cell, sizeof(cell), "%.7f", static_cast<double>(count) * quantum_deg);
    positions.push_back(std::stod(cell) * kPi / 180.0);
    smooth.push_back(1e-3 * std::sin(1e-3 * k));
  }
  EXPECT_EQ(EstimateCountsPerRev(positions), 262144);
  EXPECT_EQ(EstimateCountsPerRev(smooth), 0);  // not quantised
  positions.resize(50);
  EXPECT_EQ(EstimateCountsPerRev(positions), 0);  // too few steps to tell
}

TEST(ZeroPhaseDerivative, IsExactOnAParabolaAndDelaysNothing) {
  std::vector<double> t;
  std::vector<double> x;
  std::vector<double> s;
  for (int k = 0; k < 1000; ++k) {
    t.push_back(1e-3 * k);
    x.push_back(3.0 * t.back() * t.back());
    s.push_back(std::sin(2.0 * kPi * t.back()));
  }
  const std::vector<double> d = ZeroPhaseDerivative(t, x, 10);
  for (std::size_t k = 10; k + 10 < t.size(); ++k) EXPECT_NEAR(d[k], 6.0 * t[k], 1e-9);
  // The derivative of a sine crosses zero where the sine peaks (t = 0.25 s):
  // a causal difference over ±10 samples would cross 10 ms later.
  const std::vector<double> ds = ZeroPhaseDerivative(t, s, 10);
  EXPECT_GT(ds[249], 0.0);
  EXPECT_NEAR(ds[250], 0.0, 1e-9);
  EXPECT_LT(ds[251], 0.0);
}

}  // namespace
}  // namespace stiction::identification
