// The identification experiments over DDS, as `stiction excite --transport
// dds-lockstep` runs them: a recorder, a joint and a controller process per
// experiment on config/qos/identification.xml, the lane CSVs rebuilt from what
// the recorder saw on the wire. Lockstep reproduces the in-process run, so the
// CSVs must be byte-identical; a fit on the wire data must recover the joint.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../cli/cli_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/dds/test_ids.h"

namespace stiction::identification {
namespace {

namespace fs = std::filesystem;
using cli::test_support::ReadFile;
using cli::test_support::RunProgram;
using ::testing::HasSubstr;

const std::string kBinary = STICTION_BINARY;
const std::string kConfig = STICTION_CONFIG_DIR;

class ExciteOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("stiction_excite_dds_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_F(ExciteOverDds, RecordedOnTheWireEqualsInProcessAndFitsTheJoint) {
  const std::string domain = std::to_string(dds::PidBasedDomainId(13));
  const auto wire =
      RunProgram(kBinary, dir_,
                 {"excite", "--experiment", "all", "--transport", "dds-lockstep", "--domain",
                  domain, "--timeout", "240", "--out", (dir_ / "wire").string()},
                 800);
  ASSERT_EQ(wire.exit_code, 0) << wire.err;
  EXPECT_THAT(wire.out, HasSubstr("velocity_sweep.csv: velocity-sweep, 193070 samples"));
  EXPECT_THAT(wire.out, HasSubstr("recorded on the wire (dds-lockstep, domain " + domain + ")"));
  const auto inproc = RunProgram(
      kBinary, dir_, {"excite", "--experiment", "all", "--out", (dir_ / "inproc").string()}, 120);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.err;
  for (const char* file : {"velocity_sweep.csv", "presliding.csv", "trajectory.csv"}) {
    const std::string a = ReadFile(dir_ / "wire" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == ReadFile(dir_ / "inproc" / file)) << file << " differs from in process";
    // What ran is kept beside the data, independent of where it was started.
    const std::string stem = fs::path(file).stem().string();
    EXPECT_TRUE(fs::exists(dir_ / "wire" / "scenarios" / (stem + ".yaml"))) << stem;
    EXPECT_TRUE(fs::exists(dir_ / "wire" / "dds" / stem / "logs" / "recorder.log")) << stem;
  }
  const fs::path fitted = dir_ / "fitted.yaml";
  const auto fit = RunProgram(
      kBinary, dir_,
      {"--log-level", "warn", "fit", "--data", (dir_ / "wire" / "velocity_sweep.csv").string(),
       "--data", (dir_ / "wire" / "presliding.csv").string(), "--model", "lugre", "--out",
       fitted.string()},
      120);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const core::FrictionParams f = config::LoadFrictionFile(fitted.string());
  const core::FrictionParams truth =
      config::LoadJointFile(kConfig + "/joints/nominal.yaml").friction;
  EXPECT_NEAR(f.coulomb_nm, truth.coulomb_nm, 0.02 * truth.coulomb_nm);
  EXPECT_NEAR(f.static_nm, truth.static_nm, 0.02 * truth.static_nm);
  EXPECT_NEAR(f.sigma2_nm_s_rad, truth.sigma2_nm_s_rad, 0.02 * truth.sigma2_nm_s_rad);
  EXPECT_NEAR(f.stribeck_velocity_rad_s, truth.stribeck_velocity_rad_s,
              0.05 * truth.stribeck_velocity_rad_s);
  EXPECT_NEAR(f.sigma0_nm_rad, truth.sigma0_nm_rad, 0.10 * truth.sigma0_nm_rad);
}

// Real time is not an identification transport (states may be skipped, so the
// recording would have holes): usage error, nothing written.
TEST_F(ExciteOverDds, UnknownTransportIsBadInput) {
  const auto run = RunProgram(kBinary, dir_,
                              {"excite", "--experiment", "presliding", "--transport",
                               "dds-realtime", "--out", (dir_ / "x").string()},
                              30);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--transport"));
  EXPECT_FALSE(fs::exists(dir_ / "x" / "presliding.csv"));
}

}  // namespace
}  // namespace stiction::identification
