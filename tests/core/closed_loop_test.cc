// Closed loop on the nominal joint and the paper's trajectory, in process:
// the headline numbers of the paper, checked against this simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"
#include "stiction/core/srwnn.h"

namespace stiction::core {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

ScenarioParams Paper() { return config::LoadScenarioFile(kConfig + "/scenarios/paper.yaml"); }

const LaneSpec& Lane(const ScenarioParams& s, const std::string& name) {
  for (const LaneSpec& lane : s.lanes) {
    if (lane.name == name) return lane;
  }
  throw std::runtime_error("no lane " + name);
}

TEST(ClosedLoop, LaneRunsItsOwnJointAndTrajectory) {
  const ScenarioParams s = Paper();
  const LaneMetrics nominal = RunLane(s, Lane(s, "pd")).metrics;
  LaneSpec heavy = Lane(s, "pd");
  heavy.own_joint = true;
  heavy.joint.inertia_kg_m2 = 10.0 * s.joint.inertia_kg_m2;
  const LaneMetrics heavier = RunLane(s, heavy).metrics;
  // The scenario's joint is the same: only the lane's differs (deterministic
  // runs, so any difference is the joint's).
  EXPECT_NE(heavier.peak_error_rad, nominal.peak_error_rad);
  EXPECT_NE(heavier.rms_error_rad, nominal.rms_error_rad);
  // ... and it is exactly the run of a scenario whose own joint is that one.
  ScenarioParams heavy_scenario = s;
  heavy_scenario.joint = heavy.joint;
  InheritScenarioJointAndTrajectory(heavy_scenario);
  const LaneMetrics inherited = RunLane(heavy_scenario, Lane(heavy_scenario, "pd")).metrics;
  EXPECT_EQ(inherited.peak_error_rad, heavier.peak_error_rad);
  EXPECT_EQ(inherited.rms_torque_nm, heavier.rms_torque_nm);
  LaneSpec shifted = Lane(s, "pd");
  shifted.own_trajectory = true;
  shifted.trajectory.phase_rad = 1.0;
  double first_desired = 0.0;
  RunOptions options;
  options.on_sample = [&first_desired](const LaneSample& x) {
    if (x.cycle == 0) first_desired = x.desired.position_rad;
  };
  RunLane(s, shifted, options);
  EXPECT_NEAR(first_desired, 0.05 * std::sin(1.0), 1e-12);
}

TEST(ClosedLoop, PdPeakErrorIsNearThePapers) {
  const ScenarioParams s = Paper();
  const LaneMetrics pd = RunLane(s, Lane(s, "pd")).metrics;
  // Paper: 4.8e-3 rad with the PD-type law alone (Λ = 5, kv = 40).
  EXPECT_NEAR(pd.peak_error_rad, 4.8e-3, 0.15 * 4.8e-3);
  EXPECT_EQ(pd.window_cycles, 24000u);  // 6 s .. 30 s at 1 kHz
}

TEST(ClosedLoop, SrwnnCutsPeakErrorWithoutMoreTorque) {
  const ScenarioParams s = Paper();
  const LaneMetrics pd = RunLane(s, Lane(s, "pd")).metrics;
  const LaneMetrics paper = RunLane(s, Lane(s, "srwnn-paper")).metrics;
  const LaneMetrics tuned = RunLane(s, Lane(s, "srwnn-tuned")).metrics;
  const LaneMetrics scaled = RunLane(s, Lane(s, "srwnn")).metrics;
  // The paper's own configuration (λ = 1300) is bounded here near 11× by its
  // adaptation gain (see config/compensators/srwnn_paper.yaml); it measures
  // 9.1×. The reproduction stays within 15 % of that.
  EXPECT_NEAR(pd.peak_error_rad / paper.peak_error_rad, 9.1, 0.15 * 9.1);
  // λ = 3000 reaches the paper's 12.6× with margin (measured 20×), with the
  // fixed scale and with the self-scaling inputs (measured 19×).
  EXPECT_GE(pd.peak_error_rad / tuned.peak_error_rad, 12.6);
  EXPECT_GE(pd.peak_error_rad / scaled.peak_error_rad, 12.6);
  EXPECT_LE(paper.peak_torque_nm, 1.5 * pd.peak_torque_nm);
  EXPECT_LE(tuned.peak_torque_nm, 1.5 * pd.peak_torque_nm);
  EXPECT_LE(scaled.peak_torque_nm, 1.5 * pd.peak_torque_nm);
  EXPECT_LT(paper.rms_error_rad, pd.rms_error_rad / 8.0);
}

// The suite's speed sweep (config/scenarios/suite.yaml, entry speed_sweep.yaml;
// components/cli/src/suite.cc): θd = A sin(2πt/T) on the nominal joint for
// every T × A, each period with its own duration, scored from one period on.
// One srwnn configuration, unchanged (config/compensators/srwnn.yaml, the
// default srwnn lane), must beat PD at least tenfold in every cell without
// more than 1.5× PD's peak torque. The fixed-scale paper configuration does
// not (it falls to 0.8–1.0× at A = 0.5 rad and at T = 2 s, A = 0.05 rad).
TEST(ClosedLoop, SelfScalingSrwnnBeatsPdTenfoldAcrossSpeedSweep) {
  std::vector<config::LeftOutLane> left_out;  // the model lane, if its fit is not made yet
  const ScenarioParams base =
      config::LoadScenarioFile(kConfig + "/scenarios/speed_sweep.yaml", {}, &left_out);
  struct Period {
    double period_s;
    double duration_s;
  };
  const Period periods[] = {{2.0, 12.0}, {6.0, 30.0}, {20.0, 60.0}};
  const double amplitudes_rad[] = {0.005, 0.05, 0.5};
  // The default srwnn lane is the shipped self-scaling file, as it is.
  const std::string file = Lane(base, "srwnn").compensator_file;
  ASSERT_EQ(std::filesystem::path(file).filename(), "srwnn.yaml") << file;
  EXPECT_EQ(Lane(base, "srwnn").compensator.Get<SrwnnCompensator>().network.input_scaling,
            InputScaling::kRunningPeak);
  int fixed_scale_below_tenfold = 0;
  for (const Period& period : periods) {
    for (const double amplitude : amplitudes_rad) {
      ScenarioParams s = base;
      s.trajectory.amplitude_rad = amplitude;
      s.trajectory.period_s = period.period_s;
      s.duration_s = period.duration_s;
      s.steady_state_from_s = std::nan("");  // one period
      s.lanes = {Lane(base, "pd"), Lane(base, "srwnn"), Lane(base, "srwnn-paper")};
      InheritScenarioJointAndTrajectory(s);
      s.Validate();
      SCOPED_TRACE("T = " + std::to_string(period.period_s) +
                   " s, A = " + std::to_string(amplitude) + " rad");
      const LaneMetrics pd = RunLane(s, s.lanes[0]).metrics;
      const LaneMetrics srwnn = RunLane(s, s.lanes[1]).metrics;
      const LaneMetrics paper = RunLane(s, s.lanes[2]).metrics;
      EXPECT_EQ(pd.window_cycles, static_cast<std::uint64_t>(
                                      std::llround((period.duration_s - period.period_s) / 1e-3)));
      EXPECT_GE(pd.peak_error_rad / srwnn.peak_error_rad, 10.0);
      EXPECT_LE(srwnn.peak_torque_nm, 1.5 * pd.peak_torque_nm);
      if (pd.peak_error_rad / paper.peak_error_rad < 10.0) ++fixed_scale_below_tenfold;
    }
  }
  // What the self-scaling fixes: the fixed scale misses tenfold in most cells
  // (measured: 6 of 9).
  EXPECT_GE(fixed_scale_below_tenfold, 5);
}

TEST(ClosedLoop, FittedModelLaneCutsPdPeakErrorFiveTimes) {
  // The model lane reads out/identification/fitted_lugre.yaml, written by
  // scripts/identify.sh (the ctest fixture identify_nominal_joint) from
  // excitation runs on the simulated joint: fitted, never copied from truth.
  const ScenarioParams s = Paper();
  const LaneMetrics pd = RunLane(s, Lane(s, "pd")).metrics;
  const LaneMetrics model = RunLane(s, Lane(s, "model")).metrics;
  EXPECT_GE(pd.peak_error_rad / model.peak_error_rad, 5.0);
  EXPECT_LE(model.peak_torque_nm, 1.5 * pd.peak_torque_nm);
}

TEST(ClosedLoop, SameSeedGivesIdenticalRun) {
  const ScenarioParams s = Paper();
  std::vector<double> first;
  std::vector<double> second;
  RunOptions a;
  a.on_sample = [&first](const LaneSample& x) { first.push_back(x.commanded_torque_nm); };
  RunOptions b;
  b.on_sample = [&second](const LaneSample& x) { second.push_back(x.commanded_torque_nm); };
  RunLane(s, Lane(s, "srwnn"), a);
  RunLane(s, Lane(s, "srwnn"), b);
  ASSERT_EQ(first.size(), 30000u);
  EXPECT_EQ(first, second);
}

TEST(ClosedLoop, WeightNormStaysBoundedOverTenMinutes) {
  ScenarioParams s = Paper();
  s.duration_s = 600.0;
  // The norm breathes with each period of the trajectory; compare its peak
  // over the second minute with its peak over the last minute.
  double peak_second_minute = 0.0;
  double peak_last_minute = 0.0;
  RunOptions options;
  options.on_sample = [&](const LaneSample& x) {
    if (x.cycle >= 60000 && x.cycle < 120000) {
      peak_second_minute = std::max(peak_second_minute, x.weight_norm);
    }
    if (x.cycle >= 540000) peak_last_minute = std::max(peak_last_minute, x.weight_norm);
  };
  const LaneMetrics m = RunLane(s, Lane(s, "srwnn"), options).metrics;
  ASSERT_TRUE(std::isfinite(m.max_weight_norm));
  // Bounded: far below the projection radius (20) and no drift between the
  // second and the tenth minute.
  EXPECT_LT(m.max_weight_norm, 5.0);
  EXPECT_NEAR(peak_last_minute, peak_second_minute, 0.01 * peak_second_minute);
  EXPECT_LT(m.peak_error_rad, 1e-3);
}

}  // namespace
}  // namespace stiction::core
