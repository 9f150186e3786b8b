// The identification pipeline as a user runs it, through real files:
// excite → fit → fitted.yaml → model compensator in closed loop on the paper's
// scenario.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "stiction/cli/identify_commands.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/core/model_compensator.h"
#include "stiction/identification/recording.h"

namespace stiction::cli {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("stiction_pipeline_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    ExciteOptions excite;
    excite.experiment = "all";
    excite.joint_file = kConfig + "/joints/nominal.yaml";
    excite.out_dir = dir_->string();
    RunExcite(excite, Log());
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static spdlog::logger& Log() {
    static spdlog::logger logger("test", std::make_shared<spdlog::sinks::null_sink_mt>());
    return logger;
  }
  static std::string File(const std::string& name) { return (*dir_ / name).string(); }

  static std::filesystem::path* dir_;
};
std::filesystem::path* Pipeline::dir_ = nullptr;

core::LaneMetrics RunPaperLane(const core::CompensatorParams& compensator) {
  // Only the joint and the trajectory are used: the shipped model lane (a fit
  // that may not exist yet) is left out.
  std::vector<config::LeftOutLane> left_out;
  const core::ScenarioParams paper =
      config::LoadScenarioFile(kConfig + "/scenarios/paper.yaml", {}, &left_out);
  core::LaneSpec lane = paper.lanes.front();  // the paper's joint and trajectory
  lane.name = "lane";
  lane.compensator = compensator;
  lane.compensator_file.clear();
  return core::RunLane(paper, lane).metrics;
}

TEST_F(Pipeline, FittedLuGreModelLaneCutsPdPeakErrorFivefold) {
  FitCommandOptions fit;
  fit.data_files = {File("velocity_sweep.csv"), File("presliding.csv")};
  fit.model = "lugre";
  fit.out_file = File("fitted_lugre.yaml");
  ASSERT_EQ(RunFit(fit, Log()), kExitOk);
  ASSERT_TRUE(std::filesystem::exists(fit.out_file));

  // The compensator reads fitted.yaml as is, through a compensator file.
  const std::string compensator_file = File("model_lugre.yaml");
  std::ofstream(compensator_file) << "type: model\n"
                                     "feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0}\n"
                                     "inertia_kg_m2: 0.02\n"
                                     "observer: lugre\n"
                                     "friction_file: fitted_lugre.yaml\n";
  const core::CompensatorParams model = config::LoadCompensatorFile(compensator_file);
  ASSERT_EQ(model.type, "model");
  EXPECT_NEAR(model.Get<core::ModelCompensator>().friction.sigma0_nm_rad, 2000.0, 200.0);

  const auto pd = core::CompensatorParams::Of<core::PdCompensator>(core::FeedbackParams{});
  const core::LaneMetrics pd_metrics = RunPaperLane(pd);
  const core::LaneMetrics model_metrics = RunPaperLane(model);
  EXPECT_GE(pd_metrics.peak_error_rad / model_metrics.peak_error_rad, 5.0)
      << "pd " << pd_metrics.peak_error_rad << " rad, model " << model_metrics.peak_error_rad;
  EXPECT_LE(model_metrics.peak_torque_nm, 1.5 * pd_metrics.peak_torque_nm);
  EXPECT_EQ(model_metrics.rejected_inputs, 0u);
}

TEST_F(Pipeline, FittedStribeckFeedforwardAlsoHelps) {
  FitCommandOptions fit;
  fit.data_files = {File("velocity_sweep.csv")};
  fit.model = "stribeck";
  fit.out_file = File("fitted_stribeck.yaml");
  ASSERT_EQ(RunFit(fit, Log()), kExitOk);
  core::ModelCompensatorParams static_model;
  static_model.friction = config::LoadFrictionFile(fit.out_file);
  static_model.observer = core::FrictionObserverType::kStatic;
  const auto model = core::CompensatorParams::Of<core::ModelCompensator>(static_model);
  const auto pd = core::CompensatorParams::Of<core::PdCompensator>(core::FeedbackParams{});
  const double ratio = RunPaperLane(pd).peak_error_rad / RunPaperLane(model).peak_error_rad;
  EXPECT_GT(ratio, 2.0);
}

TEST_F(Pipeline, UnusableFitExitsOneAndWritesNothing) {
  // A sweep whose torques are finite but overflow the cost (r² = inf).
  const identification::Recording sweep = identification::ReadLaneCsv(File("velocity_sweep.csv"));
  const std::string bad = File("overflow.csv");
  {
    LaneCsvWriter csv(bad);
    for (std::size_t k = 0; k < sweep.size(); ++k) {
      core::LaneSample s;
      s.time_s = sweep.time_s[k];
      s.desired.position_rad = sweep.desired_position_rad[k];
      s.desired.velocity_rad_s = sweep.desired_velocity_rad_s[k];
      s.desired.acceleration_rad_s2 = sweep.desired_acceleration_rad_s2[k];
      s.measured_position_rad = sweep.measured_position_rad[k];
      s.applied_torque_nm = 1e200 * sweep.applied_torque_nm[k];
      csv.Write(s);
    }
    csv.Commit();
  }
  FitCommandOptions fit;
  fit.data_files = {bad};
  fit.model = "stribeck";
  fit.out_file = File("never.yaml");
  EXPECT_EQ(RunFit(fit, Log()), kExitRuntime);
  EXPECT_FALSE(std::filesystem::exists(fit.out_file));
  EXPECT_FALSE(std::filesystem::exists(fit.out_file + ".partial"));
}

TEST_F(Pipeline, BadDataIsAConfigErrorNamingFileRowAndColumn) {
  const std::string bad = File("bad.csv");
  {
    std::ifstream in(File("presliding.csv"));
    std::ofstream out(bad);
    std::string line;
    for (int l = 1; std::getline(in, line); ++l) {
      if (l == 42) line = "x" + line;
      out << line << "\n";
    }
  }
  FitCommandOptions fit;
  fit.data_files = {File("velocity_sweep.csv"), bad};
  fit.out_file = File("never.yaml");
  try {
    RunFit(fit, Log());
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":42: column 'time_s': '", 0), 0u) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(fit.out_file));
}

// A joint with gravity through the commands a user runs: `stiction excite
// --joint J.yaml` (J integrated in 200 sub-steps), then `stiction fit
// --joint-out`. The twin carries the gravity, and its friction and inertia
// are within the nominal fit's tolerances (fit_test.cc).
TEST_F(Pipeline, AJointWithGravityIsIdentifiedThroughExciteAndFit) {
  const std::filesystem::path dir = *dir_ / "gravity";
  std::filesystem::create_directories(dir);
  core::JointParams truth = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
  {
    std::ifstream in(kConfig + "/joints/nominal.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto replace = [&text](const std::string& from, const std::string& to) {
      const std::size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
    replace("gravity_nm: 0.0", "gravity_nm: 0.5");
    replace("integration_substeps: 10", "integration_substeps: 200");
    std::ofstream(dir / "joint.yaml") << text;
  }
  truth.gravity_nm = 0.5;
  for (const char* experiment : {"velocity-sweep", "presliding"}) {
    ExciteOptions excite;
    excite.experiment = experiment;
    excite.joint_file = (dir / "joint.yaml").string();
    excite.out_dir = dir.string();
    RunExcite(excite, Log());
  }
  FitCommandOptions fit;
  fit.data_files = {(dir / "velocity_sweep.csv").string(), (dir / "presliding.csv").string()};
  fit.out_file = (dir / "fitted.yaml").string();
  fit.joint_out = (dir / "twin.yaml").string();
  fit.torque_limit_nm = 10.0;
  ASSERT_EQ(RunFit(fit, Log()), kExitOk);
  const core::JointParams twin = config::LoadJointFile(fit.joint_out);
  EXPECT_NEAR(twin.gravity_nm, 0.5, 0.005);
  EXPECT_EQ(twin.stiffness_nm_rad, 0.0);  // negligible in the sweep
  const core::FrictionParams& t = truth.friction;
  const core::FrictionParams& f = twin.friction;
  EXPECT_NEAR(f.coulomb_nm, t.coulomb_nm, 0.02 * t.coulomb_nm);
  EXPECT_NEAR(f.static_nm, t.static_nm, 0.02 * t.static_nm);
  EXPECT_NEAR(f.sigma2_nm_s_rad, t.sigma2_nm_s_rad, 0.02 * t.sigma2_nm_s_rad);
  EXPECT_NEAR(f.stribeck_velocity_rad_s, t.stribeck_velocity_rad_s,
              0.05 * t.stribeck_velocity_rad_s);
  EXPECT_NEAR(f.sigma0_nm_rad, t.sigma0_nm_rad, 0.10 * t.sigma0_nm_rad);
  EXPECT_NEAR(f.sigma1_nm_s_rad, t.sigma1_nm_s_rad, 0.25 * t.sigma1_nm_s_rad);
  EXPECT_NEAR(twin.inertia_kg_m2, truth.inertia_kg_m2, 0.05 * truth.inertia_kg_m2);
}

// A joint unlike the one the experiments were written for: the arm's A1 (M
// 0.6057 kg·m², 30× the nominal joint's; Fs 0.355 N·m, under the presliding
// profile's 0.6 N·m). With the sweep's loop as written (kv 5 for M 0.02) its
// plateaus ring and none is steady, and the fit refuses to run; `excite`
// sizes the loop for the joint, and --max-torque-nm keeps the presliding run
// below break-away (0.19 N·m = 0.35·φ1, scripts/identify.sh arm). The fit
// then recovers the joint's friction as it does the nominal joint's.
TEST(ArmPipeline, AnArmJointIsIdentifiedWithTheSweepLoopSizedForItsInertia) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("stiction_arm_pipeline_test_" + std::to_string(::getpid()));
  spdlog::logger log("test", std::make_shared<spdlog::sinks::null_sink_mt>());
  const std::string joint_file = kConfig + "/joints/arm_j1.yaml";
  for (const char* experiment : {"velocity-sweep", "presliding"}) {
    ExciteOptions excite;
    excite.experiment = experiment;
    excite.joint_file = joint_file;
    excite.out_dir = dir.string();
    if (std::string(experiment) == "presliding") excite.max_torque_nm = 0.19;
    RunExcite(excite, log);
  }
  FitCommandOptions fit;
  fit.data_files = {(dir / "velocity_sweep.csv").string(), (dir / "presliding.csv").string()};
  fit.model = "lugre";
  fit.simulation_substeps = 10;  // the joint file's own integration
  fit.no_extrapolation = true;
  fit.out_file = (dir / "fitted_arm_j1.yaml").string();
  ASSERT_EQ(RunFit(fit, log), kExitOk);
  const core::FrictionParams fitted = config::LoadFrictionFile(fit.out_file);
  const core::FrictionParams truth = config::LoadJointFile(joint_file).friction;
  std::filesystem::remove_all(dir);
  EXPECT_NEAR(fitted.coulomb_nm, truth.coulomb_nm, 0.01 * truth.coulomb_nm);
  EXPECT_NEAR(fitted.static_nm, truth.static_nm, 0.01 * truth.static_nm);
  EXPECT_NEAR(fitted.stribeck_velocity_rad_s, truth.stribeck_velocity_rad_s,
              0.05 * truth.stribeck_velocity_rad_s);
  EXPECT_NEAR(fitted.sigma0_nm_rad, truth.sigma0_nm_rad, 0.05 * truth.sigma0_nm_rad);
  EXPECT_NEAR(fitted.sigma1_nm_s_rad, truth.sigma1_nm_s_rad, 0.05 * truth.sigma1_nm_s_rad);
  EXPECT_NEAR(fitted.sigma2_nm_s_rad, truth.sigma2_nm_s_rad, 0.05 * truth.sigma2_nm_s_rad);
}

}  // namespace
}  // namespace stiction::cli
