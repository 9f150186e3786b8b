// Unit tests of the comparison report (stiction/cli/report.h): the numbers in
// report.json, report.md and the printed table, and the files' atomic writing.

#include "stiction/cli/report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_test_support.h"
#include "stiction/cli/suite_report.h"
#include "temp_dir.h"

namespace stiction::cli {
namespace {

using namespace ::stiction::cli::test_support;  // NOLINT: test helpers

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

core::LaneResult Lane(const std::string& name, const std::string& compensator,
                      double peak_error_rad, double max_weight_norm = kNan) {
  core::LaneResult r;
  r.name = name;
  r.compensator = compensator;
  r.metrics.peak_error_rad = peak_error_rad;
  r.metrics.rms_error_rad = 0.61 * peak_error_rad;
  r.metrics.peak_torque_nm = 0.8657;
  r.metrics.rms_torque_nm = 0.56234;
  r.metrics.torque_energy_nm2_s = 7.5;
  r.metrics.max_weight_norm = max_weight_norm;
  r.metrics.final_weight_norm = max_weight_norm;
  r.metrics.cycles = 30000;
  return r;
}

core::ScenarioParams PaperScenario() {
  core::ScenarioParams s;  // defaults: sine A = 0.05 rad, T = 6 s, Ts = 1 ms, 30 s
  s.name = "paper";
  s.description = "test scenario";
  return s;
}

class ReportFiles : public ::stiction::test_support::TempDirTest {};

TEST(Report, ImprovementIsPdPeakErrorOverLanePeakError) {
  const Report report = BuildReport(
      PaperScenario(), "inproc", {Lane("pd", "pd", 4.8e-3), Lane("srwnn", "srwnn", 3.8e-4, 1.5)});
  ASSERT_EQ(report.lanes.size(), 2u);
  EXPECT_DOUBLE_EQ(report.lanes[0].improvement_over_pd, 1.0);
  EXPECT_DOUBLE_EQ(report.lanes[1].improvement_over_pd, 4.8e-3 / 3.8e-4);
  EXPECT_EQ(report.lanes[1].name, "srwnn");
  EXPECT_EQ(report.lanes[1].compensator, "srwnn");
  EXPECT_EQ(report.lanes[1].csv_file, "srwnn.csv");
}

TEST(Report, ImprovementUsesThePdLaneWhereverItIs) {
  const Report report = BuildReport(PaperScenario(), "inproc",
                                    {Lane("srwnn", "srwnn", 1e-3, 2.0), Lane("pd", "pd", 5e-3)});
  ASSERT_EQ(report.lanes.size(), 2u);
  EXPECT_DOUBLE_EQ(report.lanes[0].improvement_over_pd, 5.0);
  EXPECT_DOUBLE_EQ(report.lanes[1].improvement_over_pd, 1.0);
}

TEST(Report, ImprovementIsNanWithoutPdLane) {
  const Report report = BuildReport(PaperScenario(), "inproc", {Lane("srwnn", "srwnn", 1e-3, 2)});
  ASSERT_EQ(report.lanes.size(), 1u);
  EXPECT_TRUE(std::isnan(report.lanes[0].improvement_over_pd));
  const nlohmann::json json = nlohmann::json::parse(ReportJson(report));
  EXPECT_TRUE(json["lanes"][0]["improvement_over_pd"].is_null());
}

TEST(Report, CopiesScenarioFieldsAndDefaultSteadyStateStart) {
  core::ScenarioParams scenario = PaperScenario();
  scenario.duration_s = 12.0;
  scenario.seed = 7;
  const Report report = BuildReport(scenario, "inproc", {Lane("pd", "pd", 4.8e-3)});
  EXPECT_EQ(report.scenario, "paper");
  EXPECT_EQ(report.transport, "inproc");
  EXPECT_DOUBLE_EQ(report.servo_period_s, 0.001);
  EXPECT_DOUBLE_EQ(report.duration_s, 12.0);
  EXPECT_DOUBLE_EQ(report.steady_state_from_s, 6.0);  // one trajectory period
  EXPECT_EQ(report.seed, 7u);
}

TEST(Report, JsonHasTheStableFields) {
  const Report report = BuildReport(
      PaperScenario(), "inproc", {Lane("pd", "pd", 4.8e-3), Lane("srwnn", "srwnn", 3.8e-4, 1.5)});
  const nlohmann::json json = nlohmann::json::parse(ReportJson(report));
  EXPECT_EQ(json.at("scenario"), "paper");
  EXPECT_EQ(json.at("transport"), "inproc");
  EXPECT_DOUBLE_EQ(json.at("servo_period_s").get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(json.at("duration_s").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(json.at("steady_state_from_s").get<double>(), 6.0);
  ASSERT_EQ(json.at("lanes").size(), 2u);
  const nlohmann::json& srwnn = json["lanes"][1];
  EXPECT_EQ(srwnn.at("compensator"), "srwnn");
  EXPECT_DOUBLE_EQ(srwnn.at("peak_error_rad").get<double>(), 3.8e-4);
  EXPECT_DOUBLE_EQ(srwnn.at("rms_error_rad").get<double>(), 0.61 * 3.8e-4);
  EXPECT_DOUBLE_EQ(srwnn.at("peak_torque_nm").get<double>(), 0.8657);
  EXPECT_DOUBLE_EQ(srwnn.at("rms_torque_nm").get<double>(), 0.56234);
  EXPECT_DOUBLE_EQ(srwnn.at("max_weight_norm").get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(srwnn.at("improvement_over_pd").get<double>(), 4.8e-3 / 3.8e-4);
}

TEST(Report, JsonWeightNormIsNullWithoutWeights) {
  const Report report = BuildReport(PaperScenario(), "inproc", {Lane("pd", "pd", 4.8e-3)});
  const nlohmann::json json = nlohmann::json::parse(ReportJson(report));
  ASSERT_TRUE(json["lanes"][0].contains("max_weight_norm"));
  EXPECT_TRUE(json["lanes"][0]["max_weight_norm"].is_null());
  EXPECT_TRUE(json["lanes"][0]["final_weight_norm"].is_null());
  EXPECT_THAT(ReportJson(report), ::testing::Not(HasSubstr("NaN")));
}

TEST(Report, MarkdownTableAgreesWithJson) {
  const Report report =
      BuildReport(PaperScenario(), "inproc",
                  {Lane("pd", "pd", 4.8123e-3), Lane("srwnn", "srwnn", 3.8456e-4, 1.23456)});
  const nlohmann::json json = nlohmann::json::parse(ReportJson(report));
  const std::vector<std::string> rows = Lines(MarkdownTable(report));
  ASSERT_EQ(rows.size(), 4u);  // header, separator, two lanes
  EXPECT_THAT(rows[0], HasSubstr("peak error [rad]"));
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(rows[i + 2]);
    const nlohmann::json& lane = json["lanes"][i];
    const std::vector<std::string> cells = Cells(rows[i + 2]);
    ASSERT_EQ(cells.size(), 8u);
    EXPECT_EQ(cells[0], lane["name"]);
    EXPECT_EQ(cells[1], lane["compensator"]);
    // Errors at 3 significant digits or better; torques and ratios as rounded.
    const auto expect_near_relative = [](const std::string& cell, double value) {
      EXPECT_NEAR(std::stod(cell), value, 5e-3 * std::abs(value)) << cell;
    };
    expect_near_relative(cells[2], lane["peak_error_rad"].get<double>());
    expect_near_relative(cells[3], lane["rms_error_rad"].get<double>());
    EXPECT_NEAR(std::stod(cells[4]), lane["improvement_over_pd"].get<double>(), 0.05);
    EXPECT_NEAR(std::stod(cells[5]), lane["peak_torque_nm"].get<double>(), 5e-4);
    EXPECT_NEAR(std::stod(cells[6]), lane["rms_torque_nm"].get<double>(), 5e-4);
  }
  EXPECT_EQ(Cells(rows[2])[7], "—");  // pd: no weights
  EXPECT_NEAR(std::stod(Cells(rows[3])[7]), json["lanes"][1]["max_weight_norm"].get<double>(),
              5e-4);
}

TEST(Report, MarkdownReportHoldsTheTableAndNamesTheCsvFiles) {
  const Report report = BuildReport(
      PaperScenario(), "inproc", {Lane("pd", "pd", 4.8e-3), Lane("srwnn", "srwnn", 3.8e-4, 1.5)});
  const std::string markdown = ReportMarkdown(report);
  EXPECT_THAT(markdown, HasSubstr("# stiction comparison: paper"));
  EXPECT_THAT(markdown, HasSubstr(MarkdownTable(report)));
  EXPECT_THAT(markdown, HasSubstr("`pd.csv`"));
  EXPECT_THAT(markdown, HasSubstr("`srwnn.csv`"));
}

TEST_F(ReportFiles, CsvAppearsUnderItsNameOnlyAfterCommit) {
  const fs::path path = dir_ / "pd.csv";
  const fs::path partial = dir_ / "pd.csv.partial";
  {
    LaneCsvWriter csv(path.string());
    core::LaneSample sample;
    for (int k = 0; k < 3; ++k) {
      sample.time_s = 0.001 * k;
      sample.tracking_error_rad = 1e-3 * k;
      csv.Write(sample);
    }
    EXPECT_TRUE(fs::exists(partial));
    EXPECT_FALSE(fs::exists(path));
    csv.Commit();
  }
  EXPECT_FALSE(fs::exists(partial));
  ASSERT_TRUE(fs::exists(path));
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_EQ(lines.size(), 4u);  // header + 3 rows
  EXPECT_EQ(lines[0] + "\n", LaneCsvWriter::Header());
  EXPECT_EQ(lines[0].rfind("time_s,", 0), 0u);
  EXPECT_EQ(lines[2].substr(0, lines[2].find(',')), "0.001");
  const std::size_t columns = std::count(lines[0].begin(), lines[0].end(), ',');
  for (const std::string& line : lines) {
    EXPECT_EQ(static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')), columns) << line;
  }
  // No weights (NaN): the last cell is empty.
  EXPECT_EQ(lines[1].back(), ',');
}

TEST_F(ReportFiles, CsvWithoutCommitLeavesNothing) {
  const fs::path path = dir_ / "lane.csv";
  {
    LaneCsvWriter csv(path.string());
    csv.Write(core::LaneSample{});
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir_ / "lane.csv.partial"));
}

TEST_F(ReportFiles, CsvInMissingDirectoryThrowsNamingThePath) {
  const std::string path = (dir_ / "no_such_dir" / "pd.csv").string();
  try {
    LaneCsvWriter csv(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

TEST_F(ReportFiles, WriteFileAtomicallyWritesAndReplaces) {
  const fs::path path = dir_ / "report.json";
  WriteFileAtomically(path.string(), "first\n");
  EXPECT_EQ(ReadFile(path), "first\n");
  WriteFileAtomically(path.string(), "second\n");
  EXPECT_EQ(ReadFile(path), "second\n");
  EXPECT_FALSE(fs::exists(dir_ / "report.json.partial"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(ReportFiles, WriteFileAtomicallyThrowsNamingThePath) {
  const std::string path = (dir_ / "no_such_dir" / "report.json").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  EXPECT_FALSE(fs::exists(path));
}

// The suite's pivot: a scenario whose lanes share no name with the table so
// far (the arm's j1-pd…, cell16's left-j1…) starts a table of its own, and a
// DDS run's wire summaries stand under that run's note, not the last one's.
SuiteScenarioResult SuiteRun(const std::string& name, std::vector<std::string> lanes,
                             std::string note = "", std::vector<std::string> summaries = {}) {
  SuiteScenarioResult r;
  r.plan.name = name;
  r.plan.file = name + ".yaml";
  r.plan.note = std::move(note);
  double peak = 1e-3;
  for (const std::string& lane : lanes) {
    LaneReport l;
    l.name = lane;
    l.compensator = lane.find("pd") != std::string::npos ? "pd" : "srwnn";
    l.metrics.peak_error_rad = peak;
    l.improvement_over_pd = 2.0;
    r.report.lanes.push_back(l);
    peak /= 2.0;
  }
  r.joint_summaries = std::move(summaries);
  return r;
}

TEST(SuiteReport, LaneFamiliesWithNoNameInCommonGetTablesOfTheirOwn) {
  SuiteResult result;
  result.scenarios.push_back(SuiteRun("paper", {"pd", "srwnn"}));
  result.scenarios.push_back(SuiteRun("transport", {"pd", "model"}, "over DDS", {"pd: cycles 10"}));
  result.scenarios.push_back(SuiteRun("arm", {"j1-pd", "j1-srwnn"}, "the arm"));
  result.scenarios.push_back(
      SuiteRun("cell16", {"left-j1", "left-j2"}, "the cell", {"left-j1: x"}));
  const std::string pivot = PeakErrorPivot(result);
  // Three tables: header, rule and a row per scenario (4 + 3 + 3 lines), two blank lines between.
  EXPECT_EQ(std::count(pivot.begin(), pivot.end(), '\n'), 4 + 3 + 3 + 2) << pivot;
  EXPECT_THAT(pivot, HasSubstr("| scenario | transport | pd | srwnn | model |\n"));
  EXPECT_THAT(pivot, HasSubstr("\n\n| scenario | transport | j1-pd | j1-srwnn |\n"));
  EXPECT_THAT(pivot, HasSubstr("\n\n| scenario | transport | left-j1 | left-j2 |\n"));
  EXPECT_THAT(pivot, HasSubstr("| transport | inproc | 1.000e-03 | — | 5.000e-04 (2.0×) |"));

  const std::string readme = ReadmeResultsSection(result);
  EXPECT_THAT(readme, HasSubstr("- transport: over DDS.\n  - `pd: cycles 10`\n- arm: the arm.\n"));
  EXPECT_THAT(readme, HasSubstr("- cell16: the cell.\n  - `left-j1: x`\n"));
}

}  // namespace
}  // namespace stiction::cli
