// Tests of `stiction compare --suite` as a user runs it: the real binary on a
// temporary copy of config/ (so the suite file and the scenarios can be
// changed, and no fitted friction file exists there), at a short duration.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.h"
#include "stiction/cli/figures.h"
#include "stiction/cli/report.h"

namespace stiction::cli {
namespace {

using namespace ::stiction::cli::test_support;  // NOLINT: test helpers

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kBinary = STICTION_BINARY;
const std::string kConfigDir = STICTION_CONFIG_DIR;

RunResult RunStiction(const fs::path& dir, const std::vector<std::string>& args) {
  return RunProgram(kBinary, dir, args, 120);
}

// The formats of report.md (report.cc) for a JSON number.
std::string Sci(const nlohmann::json& v) {
  if (v.is_null()) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3e", v.get<double>());
  return buffer;
}
std::string Fixed(const nlohmann::json& v, int digits, const std::string& suffix = "") {
  if (v.is_null()) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v.get<double>());
  return buffer + suffix;
}

// A small suite in a copy of config/: two plain scenarios, a sweep of two
// runs and a mismatch joint whose lanes the suite tunes first, in process. The
// copy has no out/identification, so model lanes (and so tuned-model) are
// left out.
const char* const kSmallSuite =
    "suite:\n"
    "  - scenario: paper.yaml\n"
    "  - scenario: load.yaml\n"
    "    note: \"a note\"\n"
    "  - scenario: speed_sweep.yaml\n"
    "    sweep:\n"
    "      amplitudes_rad: [0.005, 0.5]\n"
    "      periods:\n"
    "        - {period_s: 2.0, duration_s: 12.0}\n"
    "  - scenario: mismatch_gms.yaml\n"
    "    tune: [pd, model, srwnn]\n";

class SuiteTest : public ::testing::Test {
 protected:
  static fs::path MakeDir(const std::string& name) {
    const fs::path dir = fs::path(::testing::TempDir()) /
                         ("stiction_suite_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(kConfigDir, dir / "config", fs::copy_options::recursive);
    WriteFile(dir / "config" / "scenarios" / "suite.yaml", kSmallSuite);
    return dir;
  }

  // One suite run shared by the tests that only read its output.
  static void SetUpTestSuite() {
    dir_ = new fs::path(MakeDir("shared"));
    run_ = new RunResult(RunStiction(
        *dir_, {"compare", "--suite", "--scenarios", (*dir_ / "config" / "scenarios").string(),
                "--out", (*dir_ / "out").string(), "--duration-scale", "0.25"}));
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*dir_, ignored);
    delete dir_;
    delete run_;
  }
  static fs::path Out() { return *dir_ / "out"; }
  static nlohmann::json Json(const fs::path& path) { return nlohmann::json::parse(ReadFile(path)); }

  static fs::path* dir_;
  static RunResult* run_;
};

fs::path* SuiteTest::dir_ = nullptr;
RunResult* SuiteTest::run_ = nullptr;

const std::vector<std::string> kRuns = {"paper", "load", "speed-sweep-T2s-A0.005",
                                        "speed-sweep-T2s-A0.5", "mismatch-gms"};

TEST_F(SuiteTest, SucceedsAndPrintsTheTable) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  EXPECT_THAT(run_->out, StartsWith("| scenario | transport | pd |"));
  // paper's lanes without the model lane: pd, pd-coulomb, srwnn, srwnn-paper, srwnn-tuned.
  EXPECT_THAT(run_->err, HasSubstr("suite 1/5 paper: lane 1/5 'pd' — about"));
  EXPECT_THAT(run_->err, HasSubstr("suite 4/5 speed-sweep-T2s-A0.5"));
  // mismatch-gms: pd, srwnn and the two tuned lanes.
  EXPECT_THAT(run_->err, HasSubstr("suite 5/5 mismatch-gms: lane 4/4 'tuned-srwnn'"));
}

TEST_F(SuiteTest, WritesEveryFileItPromises) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  for (const char* name : {"suite.md", "suite.json", "readme_results.md"}) {
    EXPECT_GT(fs::file_size(Out() / name), 100u) << name;
  }
  for (const std::string& run : kRuns) {
    SCOPED_TRACE(run);
    const fs::path dir = Out() / run;
    for (const char* name : {"report.json", "report.md", "figure4.gp", "figure4.png"}) {
      EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
    }
    const nlohmann::json report = Json(dir / "report.json");
    ASSERT_FALSE(report.at("lanes").empty());
    for (const nlohmann::json& lane : report.at("lanes")) {
      const fs::path csv = dir / lane.at("csv").get<std::string>();
      ASSERT_TRUE(fs::is_regular_file(csv)) << csv;
      // Header plus one row per cycle.
      EXPECT_EQ(Lines(ReadFile(csv)).size(), lane.at("cycles").get<std::size_t>() + 1);
    }
    for (const auto& entry : fs::directory_iterator(dir)) {
      EXPECT_NE(entry.path().extension(), ".partial") << "left over " << entry.path();
      EXPECT_NE(entry.path().filename(), "gnuplot.log") << ReadFile(entry.path());
    }
  }
}

TEST_F(SuiteTest, FiguresAreValidPngsOfNonTrivialSize) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  for (const std::string& run : kRuns) {
    const std::string png = ReadFile(Out() / run / "figure4.png");
    ASSERT_GT(png.size(), 20000u) << run;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << run;
    EXPECT_EQ(png.substr(12, 4), "IHDR") << run;
    // Width and height (big-endian) as the script asks: 1200 × 1500.
    const auto be32 = [&](std::size_t at) {
      return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
             (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
             (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
             static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 1200u) << run;
    EXPECT_EQ(be32(20), 1500u) << run;
  }
}

TEST_F(SuiteTest, ReportJsonHasEveryDesignField) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  for (const std::string& run : kRuns) {
    SCOPED_TRACE(run);
    const nlohmann::json r = Json(Out() / run / "report.json");
    EXPECT_EQ(r.at("scenario"), run);
    EXPECT_EQ(r.at("transport"), "inproc");
    for (const char* key : {"servo_period_s", "duration_s", "steady_state_from_s"}) {
      EXPECT_TRUE(r.at(key).is_number()) << key;
    }
    EXPECT_LT(r.at("steady_state_from_s").get<double>(), r.at("duration_s").get<double>());
    ASSERT_TRUE(r.at("lanes").is_array());
    for (const nlohmann::json& lane : r.at("lanes")) {
      EXPECT_TRUE(lane.at("compensator").is_string());
      for (const char* key :
           {"peak_error_rad", "rms_error_rad", "peak_torque_nm", "rms_torque_nm"}) {
        EXPECT_TRUE(lane.at(key).is_number()) << key;
        EXPECT_GE(lane.at(key).get<double>(), 0.0) << key;
      }
      const nlohmann::json& w = lane.at("max_weight_norm");
      EXPECT_TRUE(w.is_null() || w.is_number());
      EXPECT_EQ(w.is_number(), lane.at("compensator") == "srwnn") << lane.at("name");
    }
  }
  // Durations are scaled, trajectories are not: paper is 30 s × 0.25.
  const nlohmann::json paper = Json(Out() / "paper" / "report.json");
  EXPECT_DOUBLE_EQ(paper.at("duration_s").get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(paper.at("steady_state_from_s").get<double>(), 1.5);
}

// Every row of report.md's table, and of suite.md's long table, shows the
// numbers of report.json.
TEST_F(SuiteTest, MarkdownNumbersAgreeWithJson) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const std::vector<std::string> suite_md = Lines(ReadFile(Out() / "suite.md"));
  std::size_t suite_rows = 0;
  for (const std::string& run : kRuns) {
    SCOPED_TRACE(run);
    const nlohmann::json r = Json(Out() / run / "report.json");
    const std::vector<std::string> md = Lines(ReadFile(Out() / run / "report.md"));
    for (const nlohmann::json& lane : r.at("lanes")) {
      const std::string name = lane.at("name");
      const std::vector<std::string> expected = {
          name,
          lane.at("tuned").is_null()
              ? lane.at("compensator").get<std::string>()
              : lane.at("compensator").get<std::string>() + ", tuned (" +
                    lane.at("tuned").at("objective").get<std::string>() + ")",
          Sci(lane.at("peak_error_rad")),
          Sci(lane.at("rms_error_rad")),
          Fixed(lane.at("improvement_over_pd"), 1, "×"),
          Fixed(lane.at("peak_torque_nm"), 3),
          Fixed(lane.at("rms_torque_nm"), 3),
          Fixed(lane.at("max_weight_norm"), 3)};
      const auto row = std::find_if(md.begin(), md.end(), [&](const std::string& l) {
        return l.rfind("| " + name + " |", 0) == 0;
      });
      ASSERT_NE(row, md.end()) << name;
      EXPECT_EQ(Cells(*row), expected) << *row;

      std::vector<std::string> suite_expected = {run};
      suite_expected.insert(suite_expected.end(), expected.begin(), expected.end());
      const auto suite_row = std::find_if(
          suite_md.begin(), suite_md.end(),
          [&](const std::string& l) { return l.rfind("| " + run + " | " + name + " |", 0) == 0; });
      ASSERT_NE(suite_row, suite_md.end()) << name;
      EXPECT_EQ(Cells(*suite_row), suite_expected) << *suite_row;
      ++suite_rows;
    }
  }
  // paper: pd, pd-coulomb, srwnn, srwnn-paper, srwnn-tuned; the two sweep
  // runs: pd, srwnn, srwnn-paper, srwnn-tuned; load: pd, srwnn, srwnn-tuned;
  // mismatch-gms: pd, srwnn, tuned-pd, tuned-srwnn.
  EXPECT_EQ(suite_rows, 5u + 2u * 4u + 3u + 4u);

  const nlohmann::json suite = Json(Out() / "suite.json");
  ASSERT_EQ(suite.at("runs").size(), kRuns.size());
  for (std::size_t i = 0; i < kRuns.size(); ++i) {
    EXPECT_EQ(suite.at("runs")[i].at("name"), kRuns[i]);
    EXPECT_EQ(suite.at("runs")[i].at("report"), Json(Out() / kRuns[i] / "report.json"));
    EXPECT_EQ(suite.at("runs")[i].at("figure"), kRuns[i] + "/figure4.png");
  }
  EXPECT_DOUBLE_EQ(suite.at("duration_scale").get<double>(), 0.25);
}

TEST_F(SuiteTest, ModelLaneWithoutFittedFileIsLeftOutAndSaidSo) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const nlohmann::json suite = Json(Out() / "suite.json");
  const nlohmann::json& load = suite.at("runs")[1];
  ASSERT_EQ(load.at("name"), "load");
  ASSERT_EQ(load.at("skipped_lanes").size(), 1u);
  EXPECT_EQ(load.at("skipped_lanes")[0].at("lane"), "model");
  EXPECT_THAT(load.at("skipped_lanes")[0].at("reason").get<std::string>(),
              HasSubstr("fitted_lugre.yaml does not exist yet"));
  for (const nlohmann::json& lane : load.at("report").at("lanes"))
    EXPECT_NE(lane.at("name"), "model");
  EXPECT_FALSE(fs::exists(Out() / "load" / "model.csv"));
  EXPECT_THAT(run_->err, HasSubstr("load: lane 'model' left out"));
  EXPECT_THAT(ReadFile(Out() / "suite.md"), HasSubstr("load: lane `model` left out"));
}

// A `tune:` entry: each lane tuned by stiction tune's search runs beside its
// shipped lane, marked tuned in report.json and suite.md, its file written;
// the model lane without a fit is left out and so is its tuned twin.
TEST_F(SuiteTest, TunedLanesRunBesideTheShippedOnesAndAreMarkedTuned) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const nlohmann::json suite = Json(Out() / "suite.json");
  const nlohmann::json& gms = suite.at("runs")[4];
  ASSERT_EQ(gms.at("name"), "mismatch-gms");
  std::vector<std::string> skipped;
  for (const nlohmann::json& skip : gms.at("skipped_lanes")) skipped.push_back(skip.at("lane"));
  EXPECT_EQ(skipped, (std::vector<std::string>{"model", "tuned-model"}));
  // The hint names the fit made on this joint, not the nominal joint's experiments.
  EXPECT_THAT(gms.at("skipped_lanes")[0].at("reason").get<std::string>(),
              HasSubstr(" mismatch` (excites config/joints/gms.yaml and fits it)"));
  std::map<std::string, nlohmann::json> lanes;
  for (const nlohmann::json& lane : gms.at("report").at("lanes")) lanes[lane.at("name")] = lane;
  ASSERT_EQ(lanes.size(), 4u);
  for (const char* shipped : {"pd", "srwnn"}) {
    SCOPED_TRACE(shipped);
    const nlohmann::json& as_shipped = lanes.at(shipped);
    const nlohmann::json& tuned = lanes.at(std::string("tuned-") + shipped);
    EXPECT_TRUE(as_shipped.at("tuned").is_null());
    ASSERT_TRUE(tuned.at("tuned").is_object());
    EXPECT_EQ(tuned.at("tuned").at("by"), "stiction tune");
    EXPECT_EQ(tuned.at("compensator"), as_shipped.at("compensator"));
    // gms.yaml has a noise-free encoder: the tuning seed's run is the compared
    // one, and the search never returns worse than the lane as shipped.
    EXPECT_LE(tuned.at("peak_error_rad").get<double>(),
              as_shipped.at("peak_error_rad").get<double>());
    std::printf("[ measured ] mismatch-gms (x0.25): %s %.3e rad, tuned %.3e rad\n", shipped,
                as_shipped.at("peak_error_rad").get<double>(),
                tuned.at("peak_error_rad").get<double>());
    const std::string file =
        ReadFile(Out() / "mismatch-gms" / ("tuned-" + std::string(shipped) + ".yaml"));
    EXPECT_THAT(file, HasSubstr("tuned:\n  by: stiction tune\n"));
  }
  EXPECT_THAT(run_->out, HasSubstr("| tuned-pd | tuned-srwnn |"));
  EXPECT_THAT(ReadFile(Out() / "suite.md"),
              HasSubstr("| mismatch-gms | tuned-srwnn | srwnn, tuned (peak) |"));
  EXPECT_THAT(ReadFile(Out() / "suite.md"),
              HasSubstr("mismatch-gms: lane `tuned-model` left out: lane 'model' is left out, so "
                        "not tuned"));
}

TEST_F(SuiteTest, FigureScriptIsKeptAndReplotsFromTheCsvs) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const fs::path dir = Out() / "paper";
  const std::string script = ReadFile(dir / "figure4.gp");
  EXPECT_THAT(script, HasSubstr("set output \"figure4.png\""));
  EXPECT_THAT(script, HasSubstr("\"pd.csv\""));
  EXPECT_THAT(script, HasSubstr("e [rad]"));
  EXPECT_THAT(script, HasSubstr("τ [N·m]"));
  fs::remove(dir / "figure4.png");
  const std::string command =
      "cd " + ShellQuote(dir.string()) + " && " + FindGnuplot() + " figure4.gp >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_GT(fs::file_size(dir / "figure4.png"), 20000u);
}

// ---- configuration errors: nothing starts, nothing is written --------------------------

class SuiteErrorTest : public SuiteTest {
 protected:
  void SetUp() override {
    dir_here_ = MakeDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_here_, ignored);
  }
  fs::path Scenarios() const { return dir_here_ / "config" / "scenarios"; }
  RunResult RunSuite() const {
    return RunStiction(dir_here_,
                       {"compare", "--suite", "--scenarios", Scenarios().string(), "--out",
                        (dir_here_ / "out").string(), "--duration-scale", "0.1"});
  }
  void ExpectOneErrorLineAndNothingWritten(const RunResult& run) const {
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_THAT(run.err, StartsWith("stiction: error: "));
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_EQ(run.out, "");
    EXPECT_FALSE(fs::exists(dir_here_ / "out"));
  }
  void Replace(const fs::path& file, const std::string& from, const std::string& to) const {
    std::string text = ReadFile(file);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    WriteFile(file, text.replace(at, from.size(), to));
  }
  fs::path dir_here_;
};

// The error is in the last scenario of the suite: the first ones never run.
TEST_F(SuiteErrorTest, BadScenarioStopsTheSuiteBeforeAnythingRunsNamingFileAndKey) {
  const fs::path sweep = Scenarios() / "speed_sweep.yaml";
  Replace(sweep, "  period_s: 6.0\n", "  period_s: 6.0\n  frequency_hz: 0.2\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(sweep.string() + ":"));
  EXPECT_THAT(run.err, HasSubstr("unknown key trajectory.frequency_hz"));
}

TEST_F(SuiteErrorTest, OutOfRangeValueInAReferencedFileNamesScenarioAndKey) {
  const fs::path load = Scenarios() / "load.yaml";
  Replace(load, "      brake_nm: 0.4\n", "      brake_nm: -0.4\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  // load.yaml has a model lane that is left out: the line numbers are still load.yaml's.
  EXPECT_THAT(run.err,
              HasSubstr(load.string() + ":21: load.steps[0].brake_nm = -0.4 must be >= 0"));
}

TEST_F(SuiteErrorTest, BadSuiteFileNamesFileLineAndKey) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "    note: \"a note\"\n", "    transport: carrier-pigeon\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":4: suite[1].transport = carrier-pigeon must be "
                                                  "one of inproc, dds-lockstep, dds-realtime"));
}

TEST_F(SuiteErrorTest, UnknownSuiteKeyIsAnError) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "      amplitudes_rad:", "      amplitude_rad:");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":7: unknown key suite[2].sweep.amplitude_rad"));
}

// A DDS node loads the scenario file itself and would not see the sweep's
// amplitude and period: refused, not run as something else.
TEST_F(SuiteErrorTest, SweepOnADdsTransportIsAnError) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "  - scenario: speed_sweep.yaml\n",
          "  - scenario: speed_sweep.yaml\n    transport: dds-lockstep\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":6: suite[2].sweep runs in process only "
                                                  "(transport = dds-lockstep)"));
}

TEST_F(SuiteErrorTest, RecorderKeyOnAnInProcessEntryIsAnError) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "    note: \"a note\"\n", "    recorder: false\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":4: suite[1].recorder applies to a dds "
                                                  "transport only"));
}

TEST_F(SuiteErrorTest, TuningALaneTheScenarioDoesNotHaveIsAnError) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "    tune: [pd, model, srwnn]\n", "    tune: [pd, nope]\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":11: tune: lane 'nope' is not in scenario"));
}

TEST_F(SuiteErrorTest, TuneOnASweepEntryIsAnError) {
  const fs::path suite = Scenarios() / "suite.yaml";
  Replace(suite, "  - scenario: speed_sweep.yaml\n",
          "  - scenario: speed_sweep.yaml\n    tune: [pd]\n");
  const RunResult run = RunSuite();
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr(suite.string() + ":6: suite[2].tune applies to an in-process "
                                                  "entry without sweep"));
}

TEST_F(SuiteErrorTest, DurationScaleThatBreaksAScenarioIsAnError) {
  const RunResult run =
      RunStiction(dir_here_, {"compare", "--suite", "--scenarios", Scenarios().string(), "--out",
                              (dir_here_ / "out").string(), "--duration-scale", "1e-6"});
  ExpectOneErrorLineAndNothingWritten(run);
  EXPECT_THAT(run.err, HasSubstr("paper.yaml: with --duration-scale 1e-06"));
}

TEST(SuiteCli, SuiteAndScenarioExcludeEachOther) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("stiction_suite_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const RunResult run =
      RunStiction(dir, {"compare", "--suite", "--scenario", kConfigDir + "/scenarios/paper.yaml",
                        "--out", (dir / "out").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("excludes"));
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(Figure4Script, PlotsFourPanelsFromTheLaneCsvs) {
  Report report;
  report.scenario = "s";
  report.servo_period_s = 0.001;
  report.duration_s = 100.0;  // 100 000 rows: decimated to ≤ 12 000 for plotting
  report.steady_state_from_s = 6.0;
  LaneReport pd;
  pd.name = "pd";
  pd.csv_file = "pd.csv";
  LaneReport nn;
  nn.name = "srwnn";
  nn.csv_file = "srwnn.csv";
  nn.metrics.max_weight_norm = 1.0;
  report.lanes = {pd, nn};
  const std::string script = Figure4Script(report, "f.png");
  EXPECT_THAT(script, HasSubstr("set output \"f.png\""));
  EXPECT_THAT(script, HasSubstr("set multiplot layout 4,1"));
  for (const char* panel : {"(a) ", "(b) ", "(c) ", "(d) "}) EXPECT_THAT(script, HasSubstr(panel));
  EXPECT_THAT(script, HasSubstr("\"pd.csv\" skip 1 every 9 using 1:8"));      // tracking error
  EXPECT_THAT(script, HasSubstr("\"srwnn.csv\" skip 1 every 9 using 1:16"));  // weight norm
  EXPECT_THAT(script, ::testing::Not(HasSubstr("\"pd.csv\" skip 1 every 9 using 1:16")));
  EXPECT_THAT(script, HasSubstr("set arrow 1 from 6, graph 0"));
}

}  // namespace
}  // namespace stiction::cli
