// The digital twin's joint file: loads as a joint, carries the fit's friction
// and inertia, and refuses what it cannot write.
#include "stiction/identification/twin.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

struct Data {
  Recording sweep;
  Recording presliding;
};

const Data& Nominal() {
  static const Data* data = [] {
    const core::JointParams joint = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
    std::vector<core::LaneSample> sweep;
    std::vector<core::LaneSample> presliding;
    VelocitySweepParams sweep_params;
    sweep_params.profile.min_speed_rad_s = 3e-3;
    RunVelocitySweep(joint, sweep_params, 1,
                     [&](const core::LaneSample& s) { sweep.push_back(s); });
    RunPresliding(joint, PreslidingParams{}, 1,
                  [&](const core::LaneSample& s) { presliding.push_back(s); });
    return new Data{RecordingFromSamples(sweep, "sweep"),
                    RecordingFromSamples(presliding, "presliding")};
  }();
  return *data;
}

core::JointParams Load(const std::string& yaml) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("stiction_twin_test_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  {
    std::ofstream out(path);
    out << yaml;
  }
  const core::JointParams joint = config::LoadJointFile(path);
  std::filesystem::remove(path);
  return joint;
}

std::string Error(const FitResult& result, const TwinOptions& options) {
  try {
    TwinJointYaml(result, options);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TwinJointYaml, IsAJointFileWithTheFittedFrictionAndInertia) {
  const FitResult fit = FitFriction({Nominal().sweep, Nominal().presliding}, FitOptions{});
  ASSERT_TRUE(fit.usable) << fit.failure;
  TwinOptions options;
  options.torque_limit_nm = 4.0;
  options.counts_per_rev = 4096;
  const core::JointParams twin = Load(TwinJointYaml(fit, options));
  EXPECT_NEAR(twin.inertia_kg_m2, fit.Find("inertia_kg_m2")->estimate, 1e-11);  // %.10g
  EXPECT_NEAR(twin.friction.sigma1_nm_s_rad, fit.friction.sigma1_nm_s_rad, 1e-9);
  EXPECT_NEAR(twin.friction.stribeck_velocity_rad_s, fit.friction.stribeck_velocity_rad_s,
              1e-9 * fit.friction.stribeck_velocity_rad_s);  // %.10g
  EXPECT_EQ(twin.friction.model, core::FrictionModelType::kLuGre);
  EXPECT_EQ(twin.torque_limit_nm, 4.0);
  EXPECT_EQ(twin.encoder.counts_per_rev, 4096);
  EXPECT_EQ(twin.viscous_nm_s_rad, 0.0);
  EXPECT_EQ(twin.gravity_nm, 0.0);
}

TEST(TwinJointYaml, AStaticFitNeedsAGivenInertiaAndEveryTwinATorqueLimit) {
  FitOptions stribeck;
  stribeck.model = core::FrictionModelType::kStribeck;
  const FitResult fit = FitFriction({Nominal().sweep}, stribeck);
  ASSERT_TRUE(fit.usable) << fit.failure;
  TwinOptions options;
  options.torque_limit_nm = 4.0;
  EXPECT_EQ(Error(fit, options),
            "joint twin: needs the inertia: fit lugre (with presliding or trajectory data) or "
            "give inertia_kg_m2");
  options.inertia_kg_m2 = 0.03;
  const core::JointParams twin = Load(TwinJointYaml(fit, options));
  EXPECT_EQ(twin.inertia_kg_m2, 0.03);
  EXPECT_EQ(twin.friction.model, core::FrictionModelType::kStribeck);
  options.torque_limit_nm = 0.0;
  EXPECT_EQ(Error(fit, options),
            "joint twin: needs the drive's torque limit: give torque_limit_nm");
  FitResult unusable = fit;
  unusable.usable = false;
  unusable.failure = "absurd estimate";
  options.torque_limit_nm = 4.0;
  EXPECT_EQ(Error(unusable, options), "joint twin: the fit is not usable: absurd estimate");
}

// The twin in closed loop: a joint with gravity, one with viscous C (given to
// the fit) and one under a constant load, each integrated in 200 sub-steps,
// are identified through the default (continuous-time) fit; the paper's sine
// then runs on the source joint and on its twin (the load is the scenario's,
// on both), with the pd, srwnn and model lanes, the model lane fed the fit.
// Every peak error agrees within 2 %.
TEST(TwinJointYaml, ClosedLoopReproducesTheSourceJointsPeakErrors) {
  struct Case {
    const char* name;
    double gravity_nm;
    double viscous_nm_s_rad;
    double load_nm;
  };
  const Case cases[] = {
      {"gravity", 0.5, 0.0, 0.0}, {"viscous", 0.0, 0.1, 0.0}, {"load", 0.0, 0.0, 0.2}};
  for (const Case& c : cases) {
    core::JointParams source = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
    source.integration_substeps = 200;
    source.gravity_nm = c.gravity_nm;
    source.viscous_nm_s_rad = c.viscous_nm_s_rad;
    std::vector<Recording> data;
    for (const bool sweep : {true, false}) {
      core::ScenarioParams scenario = sweep
                                          ? VelocitySweepScenario(source, VelocitySweepParams{}, 1)
                                          : PreslidingScenario(source, PreslidingParams{}, 1);
      scenario.load.constant_nm = c.load_nm;
      std::vector<core::LaneSample> samples;
      RunExperiment(scenario, [&](const core::LaneSample& s) { samples.push_back(s); });
      data.push_back(RecordingFromSamples(samples, sweep ? "sweep" : "presliding"));
    }
    FitOptions fit_options;
    fit_options.viscous_nm_s_rad = c.viscous_nm_s_rad;
    const FitResult fit = FitFriction(data, fit_options);
    ASSERT_TRUE(fit.usable) << c.name << ": " << fit.failure;
    TwinOptions twin_options;
    twin_options.torque_limit_nm = source.torque_limit_nm;
    const core::JointParams twin = Load(TwinJointYaml(fit, twin_options));

    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("stiction_twin_loop_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    {
      std::ofstream out(dir / "fitted_lugre.yaml");
      out << FittedYaml(fit);
    }
    config::ConfigOptions config;
    config.fit_dir = dir.string();
    core::ScenarioParams paper =
        config::LoadScenarioFile(kConfig + "/scenarios/paper.yaml", config);
    std::filesystem::remove_all(dir);
    paper.load.constant_nm = c.load_nm;
    for (const char* lane_name : {"pd", "model", "srwnn"}) {
      const core::LaneSpec* lane = nullptr;
      for (const core::LaneSpec& l : paper.lanes) {
        if (l.name == lane_name) lane = &l;
      }
      ASSERT_NE(lane, nullptr) << lane_name;
      double peak[2] = {0.0, 0.0};
      for (int which = 0; which < 2; ++which) {
        core::LaneSpec run = *lane;
        run.joint = which == 0 ? source : twin;
        peak[which] = core::RunLane(paper, run).metrics.peak_error_rad;
      }
      EXPECT_NEAR(peak[1], peak[0], 0.02 * peak[0])
          << c.name << " joint, " << lane_name << ": twin " << peak[1] << " rad, source " << peak[0]
          << " rad";
      std::printf("%s joint, %s lane: peak error source %.4e rad, twin %.4e rad (%+.2f %%)\n",
                  c.name, lane_name, peak[0], peak[1], 100.0 * (peak[1] / peak[0] - 1.0));
    }
  }
}

}  // namespace
}  // namespace stiction::identification
