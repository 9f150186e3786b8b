// Compensator files written by CompensatorYaml (what `stiction tune` writes)
// read back by the strict reader to the same configuration, and the `tuned:`
// mark read strictly.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/srwnn.h"

namespace stiction::config {
namespace {

using namespace ::stiction::core;  // NOLINT: the params structs the files are read into

namespace fs = std::filesystem;
const std::string kConfigDir = STICTION_CONFIG_DIR;

class CompensatorYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("stiction_writer_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `params` written to a file in dir_ and read back.
  CompensatorParams RoundTrip(const CompensatorParams& params, std::string* text = nullptr) {
    const std::string yaml = CompensatorYaml(params, dir_.string());
    if (text != nullptr) *text = yaml;
    Write("written.yaml", yaml);
    return LoadCompensatorFile((dir_ / "written.yaml").string());
  }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }

  fs::path dir_;
};

TEST_F(CompensatorYamlTest, ShippedPdAndSrwnnFilesReadBackToTheSameText) {
  for (const char* file :
       {"pd.yaml", "pd_robust.yaml", "srwnn.yaml", "srwnn_paper.yaml", "srwnn_tuned.yaml"}) {
    const CompensatorParams shipped = LoadCompensatorFile(kConfigDir + "/compensators/" + file);
    std::string first;
    const CompensatorParams back = RoundTrip(shipped, &first);
    EXPECT_EQ(back.type, shipped.type) << file;
    EXPECT_EQ(CompensatorYaml(back, dir_.string()), first) << file;
  }
}

TEST_F(CompensatorYamlTest, SrwnnValuesSurviveTheRoundTrip) {
  SrwnnParams p =
      LoadCompensatorFile(kConfigDir + "/compensators/srwnn.yaml").Get<SrwnnCompensator>();
  p.feedback.kv_nm_s_rad = 18.0498;
  p.feedback.error_rate_filter_hz = 495.824;
  p.adaptation.learning_rate = 6660.86;
  p.robust.gain_nm = 0.00395397;
  p.robust.boundary_layer_rad_s = 0.0499761;
  p.network.dilation[3] = 7.5;  // row 1, node 1
  const SrwnnParams back =
      RoundTrip(CompensatorParams::Of<SrwnnCompensator>(p)).Get<SrwnnCompensator>();
  EXPECT_EQ(back.feedback.kv_nm_s_rad, 18.0498);
  EXPECT_EQ(back.feedback.error_rate_filter_hz, 495.824);
  EXPECT_EQ(back.adaptation.learning_rate, 6660.86);
  EXPECT_EQ(back.robust.gain_nm, 0.00395397);
  EXPECT_EQ(back.robust.boundary_layer_rad_s, 0.0499761);
  EXPECT_EQ(back.network.dilation, p.network.dilation);
  EXPECT_EQ(back.network.input_scale_floor, p.network.input_scale_floor);
  EXPECT_EQ(back.network.inputs, p.network.inputs);
}

TEST_F(CompensatorYamlTest, ModelFileNamesItsFitRelativeToTheFile) {
  Write("fitted.yaml",
        "friction:\n  model: lugre\n  sigma0_nm_rad: 2000\n  sigma1_nm_s_rad: 2\n"
        "  sigma2_nm_s_rad: 0.3\n  coulomb_nm: 0.85\n  static_nm: 1.2\n"
        "  stribeck_velocity_rad_s: 0.01\n");
  Write("model.yaml",
        "type: model\nfeedback: {lambda_per_s: 5, kv_nm_s_rad: 40}\ninertia_kg_m2: 0.02\n"
        "observer: lugre\nfriction_file: fitted.yaml\n");
  const CompensatorParams model = LoadCompensatorFile((dir_ / "model.yaml").string());
  std::string text;
  const CompensatorParams back = RoundTrip(model, &text);
  EXPECT_NE(text.find("friction_file: fitted.yaml"), std::string::npos) << text;
  EXPECT_EQ(back.Get<ModelCompensator>().friction.coulomb_nm, 0.85);
}

TEST_F(CompensatorYamlTest, TunedMarkIsWrittenAndRead) {
  CompensatorParams pd = LoadCompensatorFile(kConfigDir + "/compensators/pd.yaml");
  EXPECT_FALSE(pd.tuned.has_value());
  pd.tuned = TunedMark{"stiction tune", "rms", 1.25e-4};
  const CompensatorParams back = RoundTrip(pd);
  ASSERT_TRUE(back.tuned.has_value());
  EXPECT_EQ(back.tuned->by, "stiction tune");
  EXPECT_EQ(back.tuned->objective, "rms");
  EXPECT_EQ(back.tuned->objective_value_rad, 1.25e-4);
}

TEST_F(CompensatorYamlTest, TunedMarkIsReadStrictly) {
  const std::string pd = "type: pd\nfeedback: {lambda_per_s: 5, kv_nm_s_rad: 40}\n";
  Write("extra.yaml",
        pd + "tuned: {by: me, objective: peak, objective_value_rad: 1e-4, when: now}\n");
  Write("objective.yaml", pd + "tuned: {by: me, objective: best, objective_value_rad: 1e-4}\n");
  Write("missing.yaml", pd + "tuned: {by: me, objective: peak}\n");
  const auto message = [&](const std::string& name) {
    try {
      LoadCompensatorFile((dir_ / name).string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("extra.yaml").find("tuned.when"), std::string::npos) << message("extra.yaml");
  EXPECT_NE(message("objective.yaml").find("tuned.objective = 'best' must be one of: peak, rms"),
            std::string::npos)
      << message("objective.yaml");
  EXPECT_NE(message("missing.yaml").find("tuned.objective_value_rad"), std::string::npos)
      << message("missing.yaml");
}

TEST_F(CompensatorYamlTest, KindsWithoutAWriterAreRefused) {
  const CompensatorParams coulomb =
      LoadCompensatorFile(kConfigDir + "/compensators/pd_coulomb.yaml");
  EXPECT_THROW(CompensatorYaml(coulomb, dir_.string()), std::invalid_argument);
}

}  // namespace
}  // namespace stiction::config
