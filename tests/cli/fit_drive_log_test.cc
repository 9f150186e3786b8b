// `stiction fit` on the shipped example drive logs (config/examples/: a joint
// unlike the nominal one, logged at 2 kHz with jitter in ms, degrees and
// mN·m), as the README's "Identify your own drive" runs it: the import's
// report, the recovered joint, the --plots figures and the --joint-out twin;
// and bad input that writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli_test_support.h"
#include "stiction/config/config_files.h"

namespace stiction::cli {
namespace {

namespace fs = std::filesystem;
using test_support::RunProgram;

const std::string kBinary = STICTION_BINARY;
const std::string kConfig = STICTION_CONFIG_DIR;

class FitDriveLog : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("stiction_fit_drive_log_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> FitArgs(const std::string& sweep) const {
    return {"--log-level",
            "warn",
            "fit",
            "--data",
            sweep,
            "--data",
            kConfig + "/examples/drive_presliding.csv",
            "--columns",
            "time=time_ms,position=joint_pos_deg,torque=motor_torque_mNm",
            "--units",
            "position=deg,torque=mNm,time=ms",
            "--model",
            "lugre",
            "--out",
            (dir_ / "fitted.yaml").string(),
            "--plots",
            (dir_ / "plots").string(),
            "--joint-out",
            (dir_ / "joint.yaml").string(),
            "--torque-limit-nm",
            "5"};
  }
  fs::path dir_;
};

void ExpectWithin(double estimate, double truth, double fraction, const char* name) {
  EXPECT_NEAR(estimate, truth, fraction * truth) << name;
}

TEST_F(FitDriveLog, ExampleDriveLogIsImportedFittedAndPlotted) {
  const auto run = RunProgram(kBinary, dir_, FitArgs(kConfig + "/examples/drive_sweep.csv"), 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("drive_sweep.csv: 71523 rows, velocity-sweep"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("resampled to a uniform 0.5 ms grid"), std::string::npos);
  EXPECT_NE(run.out.find("experiment: velocity-sweep (detected: "), std::string::npos);
  EXPECT_NE(run.out.find("experiment: presliding (detected: "), std::string::npos);

  // The joint behind the logs, within the noisy-encoder tolerances of the
  // nominal fit (the example's encoder has 2^20 counts/rev and noise).
  const core::JointParams truth = config::LoadJointFile(kConfig + "/examples/drive_joint.yaml");
  const core::FrictionParams fitted = config::LoadFrictionFile((dir_ / "fitted.yaml").string());
  const core::FrictionParams& t = truth.friction;
  ExpectWithin(fitted.coulomb_nm, t.coulomb_nm, 0.10, "coulomb_nm");
  ExpectWithin(fitted.static_nm, t.static_nm, 0.10, "static_nm");
  ExpectWithin(fitted.stribeck_velocity_rad_s, t.stribeck_velocity_rad_s, 0.10, "vs");
  ExpectWithin(fitted.sigma2_nm_s_rad, t.sigma2_nm_s_rad, 0.10, "sigma2");
  ExpectWithin(fitted.sigma0_nm_rad, t.sigma0_nm_rad, 0.25, "sigma0");
  ExpectWithin(fitted.sigma1_nm_s_rad, t.sigma1_nm_s_rad, 0.25, "sigma1");

  for (const char* figure : {"static_map", "run_1_drive_presliding", "parameters"}) {
    const fs::path png = dir_ / "plots" / (std::string(figure) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 10000u) << png;  // a drawn figure, not an empty canvas
    const std::string bytes = test_support::ReadFile(png);
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
    EXPECT_TRUE(fs::exists(dir_ / "plots" / (std::string(figure) + ".gp"))) << figure;
    EXPECT_TRUE(fs::exists(dir_ / "plots" / (std::string(figure) + ".csv"))) << figure;
    EXPECT_NE(run.out.find("wrote " + png.string()), std::string::npos) << figure;
  }
  EXPECT_FALSE(fs::exists(dir_ / "plots" / "gnuplot.log"));  // no warnings left

  // The twin: a joint file with the fitted friction and inertia, the given
  // torque limit and the encoder resolution read off the position steps.
  EXPECT_NE(run.out.find("encoder: 1048576 counts/rev (estimated from the position steps)"),
            std::string::npos);
  const core::JointParams twin = config::LoadJointFile((dir_ / "joint.yaml").string());
  EXPECT_EQ(twin.encoder.counts_per_rev, truth.encoder.counts_per_rev);
  EXPECT_EQ(twin.torque_limit_nm, 5.0);
  EXPECT_EQ(twin.friction.sigma0_nm_rad, fitted.sigma0_nm_rad);
  EXPECT_EQ(twin.friction.static_nm, fitted.static_nm);
  ExpectWithin(twin.inertia_kg_m2, truth.inertia_kg_m2, 0.10, "inertia");
}

// The example's source ran 10 sub-steps per 0.1 ms. Simulated once in 10
// sub-steps per 0.5 ms sample (the fit's former default) the numerical
// damping is absorbed into σ1; the default integration (sub-steps of at most
// 50 µs, Richardson-extrapolated) moves σ1 towards the truth.
TEST_F(FitDriveLog, TheDefaultIntegrationMovesSigma1TowardsTheContinuousJoint) {
  const core::JointParams truth = config::LoadJointFile(kConfig + "/examples/drive_joint.yaml");
  std::vector<double> sigma1;
  for (const bool single : {true, false}) {
    std::vector<std::string> args = FitArgs(kConfig + "/examples/drive_sweep.csv");
    args.resize(args.size() - 6);  // no plots, no twin
    if (single) args.insert(args.end(), {"--substeps", "10", "--no-extrapolation"});
    const auto run = RunProgram(kBinary, dir_, args, 120);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    if (!single) {
      EXPECT_NE(run.out.find("10 and 20 sub-steps per sample, Richardson-extrapolated"),
                std::string::npos)
          << run.out;
    }
    sigma1.push_back(config::LoadFrictionFile((dir_ / "fitted.yaml").string()).sigma1_nm_s_rad);
  }
  const double t = truth.friction.sigma1_nm_s_rad;
  EXPECT_LT(std::abs(sigma1[1] - t), 0.5 * std::abs(sigma1[0] - t))
      << "sigma1 at 10 sub-steps " << sigma1[0] << ", by default " << sigma1[1] << ", truth " << t;
}

TEST_F(FitDriveLog, SeveralModelsAreComparedAndTheRecommendedOneIsWritten) {
  std::vector<std::string> args = FitArgs(kConfig + "/examples/drive_sweep.csv");
  args.resize(args.size() - 6);  // no plots, no twin
  *std::find(args.begin(), args.end(), "lugre") = "coulomb-viscous,stribeck,lugre";
  const auto run = RunProgram(kBinary, dir_, args, 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* row : {"| coulomb-viscous | 2 | ", "| stribeck | 4 | ", "| lugre | 7 | "}) {
    EXPECT_NE(run.out.find(row), std::string::npos) << row << "\n" << run.out;
  }
  EXPECT_NE(run.out.find("recommended: lugre: its steady state is the Stribeck curve"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(config::LoadFrictionFile((dir_ / "fitted.yaml").string()).model,
            core::FrictionModelType::kLuGre);
}

TEST_F(FitDriveLog, AJointOutWithoutATorqueLimitIsRefusedBeforeAnything) {
  std::vector<std::string> args = FitArgs(kConfig + "/examples/drive_sweep.csv");
  args.resize(args.size() - 2);
  const auto run = RunProgram(kBinary, dir_, args, 60);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "stiction: error: --joint-out needs the drive's torque limit: give "
            "--torque-limit-nm\n");
  EXPECT_FALSE(fs::exists(dir_ / "fitted.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "joint.yaml"));
}

TEST_F(FitDriveLog, ABadDriveLogWritesNothingAndExitsTwo) {
  // The example sweep with its time column running backwards at row 1000.
  const std::vector<std::string> lines =
      test_support::Lines(test_support::ReadFile(kConfig + "/examples/drive_sweep.csv"));
  std::string text;
  for (std::size_t i = 0; i < 2000; ++i) {
    std::string line = lines[i];
    if (i == 999) line = line.substr(0, line.rfind(',')) + ",0.0";
    text += line + "\n";
  }
  const fs::path bad = dir_ / "bad_sweep.csv";
  test_support::WriteFile(bad, text);
  const auto run = RunProgram(kBinary, dir_, FitArgs(bad.string()), 60);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(bad.string() +
                         ":1000: column 'time_ms': 0 does not come after the previous row's "),
            std::string::npos)
      << run.err;
  EXPECT_EQ(test_support::Lines(run.err).size(), 1u) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "fitted.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "plots"));
  EXPECT_FALSE(fs::exists(dir_ / "joint.yaml"));
}

// --out into a directory that does not exist yet: it is made. Into one that
// cannot be made (its parent is a file): refused once the logs are read, in
// one line, before the fit runs (it used to fit for seconds and then fail).
TEST_F(FitDriveLog, OutputDirectoriesAreMadeOrRefusedBeforeTheFit) {
  std::vector<std::string> args = FitArgs(kConfig + "/examples/drive_sweep.csv");
  const auto out = std::find(args.begin(), args.end(), "--out") + 1;
  *out = (dir_ / "new" / "fits" / "fitted.yaml").string();
  const auto made = RunProgram(kBinary, dir_, args, 120);
  EXPECT_EQ(made.exit_code, 0) << made.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new" / "fits" / "fitted.yaml"));

  test_support::WriteFile(dir_ / "a_file", "x\n");
  *out = (dir_ / "a_file" / "fitted.yaml").string();
  const auto refused = RunProgram(kBinary, dir_, args, 60);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("stiction: error: --out " + (dir_ / "a_file").string() +
                             ": cannot create or write the directory"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(test_support::Lines(refused.err).size(), 1u) << refused.err;
  EXPECT_EQ(refused.out.find("| parameter | estimate"), std::string::npos) << "no fit ran:\n"
                                                                           << refused.out;
}

}  // namespace
}  // namespace stiction::cli
