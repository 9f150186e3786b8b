// `stiction tune` as a user runs it: the real binary on config/scenarios/paper.yaml,
// its tuned file read back by `stiction compare` (the strict reader, the
// report's tuned mark) and the figures checked there, on the full 30 s
// scenario, not on tune's own account of them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/compensator.h"

namespace stiction::cli {
namespace {

using namespace ::stiction::cli::test_support;  // NOLINT: test helpers

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kBinary = STICTION_BINARY;
const std::string kConfigDir = STICTION_CONFIG_DIR;
const std::string kPaper = kConfigDir + "/scenarios/paper.yaml";

class Tune : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("stiction_tune_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Stiction(const std::vector<std::string>& args, int timeout_s = 120) {
    return RunProgram(kBinary, dir_, args, timeout_s);
  }

  // `stiction tune` on paper.yaml's lane `lane`, into `out`, with its
  // defaults (120 simulations of the full 30 s; a few seconds).
  RunResult TunePaper(const std::string& lane, const fs::path& out) {
    return Stiction({"tune", "--scenario", kPaper, "--lane", lane, "--out", out.string()});
  }

  // report.json of `stiction compare` on paper.yaml's joint and trajectory
  // with the lanes pd (as shipped), `lane` (as shipped) and `tuned` (the file).
  nlohmann::json Compare(const std::string& lane, const fs::path& tuned) {
    std::string scenario;
    for (const std::string& line : Lines(ReadFile(kPaper))) {
      if (line.rfind("lanes:", 0) == 0) break;
      scenario += line.rfind("joint:", 0) == 0 ? "joint: " + kConfigDir + "/joints/nominal.yaml\n"
                                               : line + "\n";
    }
    const std::string shipped = lane == "pd" ? "pd.yaml" : "srwnn.yaml";
    scenario += "lanes:\n  - name: pd\n    compensator: " + kConfigDir + "/compensators/pd.yaml\n";
    if (lane != "pd") {
      scenario += "  - name: " + lane + "\n    compensator: " + kConfigDir + "/compensators/" +
                  shipped + "\n";
    }
    scenario += "  - name: tuned\n    compensator: " + tuned.string() + "\n";
    WriteFile(dir_ / "scenario.yaml", scenario);
    const RunResult compare = Stiction({"compare", "--scenario", (dir_ / "scenario.yaml").string(),
                                        "--out", (dir_ / "compare").string()});
    EXPECT_EQ(compare.exit_code, 0) << compare.err;
    return nlohmann::json::parse(ReadFile(dir_ / "compare" / "report.json"));
  }

  static const nlohmann::json& LaneNamed(const nlohmann::json& report, const std::string& name) {
    for (const nlohmann::json& lane : report["lanes"]) {
      if (lane["name"] == name) return lane;
    }
    throw std::runtime_error("no lane " + name);
  }

  fs::path dir_;
};

TEST_F(Tune, TunedSrwnnIsThirtyTimesBetterThanPdWithinTheTorqueBound) {
  const fs::path out = dir_ / "srwnn_tuned.yaml";
  const RunResult tune = TunePaper("srwnn", out);
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  // One progress line per batch of 10 simulations, and the summary.
  EXPECT_THAT(tune.err, HasSubstr("tune: 10/120 simulations"));
  EXPECT_THAT(tune.out, HasSubstr("tuned lane 'srwnn' (srwnn)"));

  const std::string text = ReadFile(out);
  EXPECT_THAT(text, HasSubstr("# Made by: stiction tune --scenario " + kPaper));
  EXPECT_THAT(text, HasSubstr("# Search: NLopt BOBYQA, "));
  EXPECT_THAT(text, HasSubstr("# History:"));
  EXPECT_THAT(text, HasSubstr("tuned:\n  by: stiction tune\n  objective: peak\n"));

  // The file is a compensator file like the shipped ones.
  const core::CompensatorParams tuned = config::LoadCompensatorFile(out.string());
  EXPECT_EQ(tuned.type, "srwnn");
  ASSERT_TRUE(tuned.tuned.has_value());
  EXPECT_EQ(tuned.tuned->objective, "peak");

  const nlohmann::json report = Compare("srwnn", out);
  const nlohmann::json& pd = LaneNamed(report, "pd");
  const nlohmann::json& lane = LaneNamed(report, "tuned");
  EXPECT_TRUE(LaneNamed(report, "srwnn")["tuned"].is_null());
  ASSERT_TRUE(lane["tuned"].is_object());
  EXPECT_EQ(lane["tuned"]["by"], "stiction tune");
  const double improvement =
      pd["peak_error_rad"].get<double>() / lane["peak_error_rad"].get<double>();
  EXPECT_GE(improvement, 30.0) << "tuned srwnn " << lane["peak_error_rad"] << " rad, pd "
                               << pd["peak_error_rad"] << " rad";
  EXPECT_LE(lane["peak_torque_nm"].get<double>(), 1.5 * pd["peak_torque_nm"].get<double>());
  EXPECT_THAT(ReadFile(dir_ / "compare" / "report.md"),
              HasSubstr("| tuned | srwnn, tuned (peak) |"));
}

TEST_F(Tune, TunedPdIsNoWorseThanTheShippedPd) {
  const fs::path out = dir_ / "pd_tuned.yaml";
  const RunResult tune = TunePaper("pd", out);
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const nlohmann::json report = Compare("pd", out);
  const nlohmann::json& pd = LaneNamed(report, "pd");
  const nlohmann::json& lane = LaneNamed(report, "tuned");
  EXPECT_LE(lane["peak_error_rad"].get<double>(), pd["peak_error_rad"].get<double>());
  EXPECT_LE(lane["peak_torque_nm"].get<double>(), 1.5 * pd["peak_torque_nm"].get<double>());
  // The shipped pd lane stays the baseline: the tuned one is compared with it.
  EXPECT_DOUBLE_EQ(pd["improvement_over_pd"].get<double>(), 1.0);
}

TEST_F(Tune, IsDeterministicForASeed) {
  const fs::path out = dir_ / "tuned.yaml";
  // A shorter search: the two runs must agree to the byte, not be good.
  const std::vector<std::string> args = {
      "tune", "--scenario", kPaper, "--lane", "srwnn", "--out", out.string(), "--max-evaluations",
      "20",   "--duration", "9",    "--seed", "5"};
  const RunResult first = Stiction(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string first_text = ReadFile(out);
  fs::remove(out);
  const RunResult second = Stiction(args);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(ReadFile(out), first_text);
  EXPECT_THAT(first_text, HasSubstr("--seed 5"));
}

struct BadTune {
  const char* what;
  std::vector<std::string> args;  // after "tune --scenario paper.yaml --out OUT"
  const char* message;
};

TEST_F(Tune, BadInputIsOneLineExitTwoAndNothingWritten) {
  // A scenario without a pd lane.
  std::string no_pd;
  for (const std::string& line : Lines(ReadFile(kPaper))) {
    if (line.rfind("lanes:", 0) == 0) break;
    no_pd += line.rfind("joint:", 0) == 0 ? "joint: " + kConfigDir + "/joints/nominal.yaml\n"
                                          : line + "\n";
  }
  no_pd += "lanes:\n  - name: srwnn\n    compensator: " + kConfigDir + "/compensators/srwnn.yaml\n";
  WriteFile(dir_ / "no_pd.yaml", no_pd);

  const std::vector<BadTune> cases = {
      {"unknown lane",
       {"--scenario", kPaper, "--lane", "nope"},
       "lane 'nope' is not in scenario paper (its lanes: pd, pd-coulomb, model, srwnn,"},
      {"untunable lane",
       {"--scenario", kPaper, "--lane", "pd-coulomb"},
       "lane 'pd-coulomb' (compensator pd-coulomb) cannot be tuned"},
      {"no pd lane",
       {"--scenario", (dir_ / "no_pd.yaml").string(), "--lane", "srwnn"},
       "has no pd lane (as shipped) for the peak-torque constraint"},
      {"torque ratio",
       {"--scenario", kPaper, "--lane", "pd", "--max-torque-ratio", "-1"},
       "--max-torque-ratio"},
      {"gain margin",
       {"--scenario", kPaper, "--lane", "pd", "--min-gain-margin", "0.5"},
       "--min-gain-margin"},
      {"command delay",
       {"--scenario", kPaper, "--lane", "pd", "--command-delay-periods", "11"},
       "--command-delay-periods"},
      {"evaluations",
       {"--scenario", kPaper, "--lane", "pd", "--max-evaluations", "0"},
       "--max-evaluations"},
      {"duration",
       {"--scenario", kPaper, "--lane", "pd", "--duration", "3"},
       "--duration = 3 s must be longer than the steady-state window's start (6 s)"},
  };
  for (const BadTune& c : cases) {
    const fs::path out = dir_ / "out" / "tuned.yaml";
    std::vector<std::string> args = {"tune", "--out", out.string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const RunResult run = Stiction(args);
    EXPECT_EQ(run.exit_code, 2) << c.what << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.what;
    EXPECT_EQ(Lines(run.err).size(), 1u) << c.what << ": " << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.what;
  }
}

}  // namespace
}  // namespace stiction::cli
