// The catalogue of bad input: every case runs the real `stiction` binary on
// files written into a temporary directory and asserts what the user sees —
// the exit code, exactly one "stiction: error: ..." line naming the file,
// field and value, and that no complete output was written. The table is
// also the documentation of those messages (README "Bad input").

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli_test_support.h"
#include "stiction/dds/test_ids.h"

namespace stiction::cli {
namespace {

using namespace ::stiction::cli::test_support;  // NOLINT: test helpers

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kBinary = STICTION_BINARY;
const std::string kConfigDir = STICTION_CONFIG_DIR;

// File contents that are not text: made as a directory or a FIFO.
const std::string kMakeDirectory = "<directory>";
const std::string kMakeFifo = "<fifo>";

struct Case {
  std::string name;
  // name → content, written into the case's directory before the run.
  std::vector<std::pair<std::string, std::string>> files;
  // argv of `stiction`; {dir} is the case's directory, {out} an output
  // directory inside it that must stay empty, {config} the shipped config/,
  // {domain} a pid-based DDS domain id.
  std::vector<std::string> args;
  int exit_code{2};
  // Substrings of the one error line (same placeholders).
  std::vector<std::string> messages;
};

// gtest prints a failing case by its name.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' not in the base text";
    return text;
  }
  return text.replace(at, from.size(), to);
}

// A valid joint file (line numbers in comments).
const std::string kJoint =
    "inertia_kg_m2: 0.02\n"               // 1
    "torque_limit_nm: 10.0\n"             // 2
    "friction:\n"                         // 3
    "  model: lugre\n"                    // 4
    "  sigma0_nm_rad: 2000.0\n"           // 5
    "  sigma1_nm_s_rad: 2.0\n"            // 6
    "  sigma2_nm_s_rad: 0.3\n"            // 7
    "  coulomb_nm: 0.85\n"                // 8
    "  static_nm: 1.2\n"                  // 9
    "  stribeck_velocity_rad_s: 0.01\n";  // 10

// A valid 1 s scenario on joint.yaml beside it and the shipped PD file.
std::string Scenario() {
  return "name: bad-input\n"                                               // 1
         "servo_period_s: 0.001\n"                                         // 2
         "duration_s: 1.0\n"                                               // 3
         "joint: joint.yaml\n"                                             // 4
         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 0.5}\n"  // 5
         "lanes:\n"                                                        // 6
         "  - name: pd\n"                                                  // 7
         "    compensator: " +
         kConfigDir + "/compensators/pd.yaml\n";  // 8
}

std::string ScenarioWith(const std::string& from, const std::string& to) {
  return Replace(Scenario(), from, to);
}
std::string JointWith(const std::string& from, const std::string& to) {
  return Replace(kJoint, from, to);
}

// A valid lane CSV for `fit`: the columns the fits need, `rows` samples.
const std::string kCsvHeader =
    "time_s,desired_position_rad,desired_velocity_rad_s,desired_acceleration_rad_s2,"
    "measured_position_rad,applied_torque_nm";
std::string LaneCsv(int rows) {
  std::string text = kCsvHeader + "\n";
  for (int i = 0; i < rows; ++i) {
    text += std::to_string(i * 0.001) + ",0.01,0.0,0.0," + std::to_string(i * 1e-6) + ",0.5\n";
  }
  return text;
}
// The valid CSV with data line `line` (the header is line 1) replaced.
std::string LaneCsvWithLine(int line, const std::string& replacement) {
  std::vector<std::string> lines = Lines(LaneCsv(20));
  lines[static_cast<std::size_t>(line - 1)] = replacement;
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// A valid drive log for `fit --columns`: a 1 kHz, 1 Hz sine in degrees and
// mN·m, with a text column; `replace` swaps data line `line` (header = 1).
std::string DriveLog(int line = 0, const std::string& replacement = "") {
  std::string text = "t,state,pos_deg,tau_mNm\n";
  for (int i = 0; i < 100; ++i) {
    const std::string row = i + 2 == line
                                ? replacement
                                : std::to_string(i * 0.001) + ",OP," +
                                      std::to_string(5.0 * std::sin(6.283 * i * 0.001)) + "," +
                                      std::to_string(400.0 * std::cos(6.283 * i * 0.001));
    text += row + "\n";
  }
  return text;
}
// `fit` of the drive log {dir}/log.csv with these units (and plots), into {out}.
std::vector<std::string> FitDriveLog(const std::string& units = "position=deg,torque=mNm") {
  return {"fit",
          "--data",
          "{dir}/log.csv",
          "--columns",
          "time=t,position=pos_deg,torque=tau_mNm",
          "--units",
          units,
          "--model",
          "lugre",
          "--out",
          "{out}/fitted.yaml",
          "--plots",
          "{out}/plots"};
}

// `compare` on {dir}/s.yaml, writing into {out}.
std::vector<std::string> Compare() {
  return {"compare", "--scenario", "{dir}/s.yaml", "--out", "{out}"};
}
// `fit` of {dir}/data.csv into {out}/fitted.yaml.
std::vector<std::string> Fit() {
  return {"fit", "--data", "{dir}/data.csv", "--model", "lugre", "--out", "{out}/fitted.yaml"};
}
// `stiction joint` on the valid scenario with extra arguments; it must fail
// before any DDS entity exists, so it records and writes stats into {out}.
std::vector<std::string> Joint(std::vector<std::string> extra, const std::string& lane = "pd") {
  std::vector<std::string> args = {"joint", "--config", "{dir}/s.yaml",     "--lane",
                                   lane,    "--domain", "{domain}",         "--record",
                                   "{out}", "--stats",  "{out}/stats.json", "--startup-timeout",
                                   "5"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

const std::vector<std::pair<std::string, std::string>> kValidScenario = {{"s.yaml", Scenario()},
                                                                         {"joint.yaml", kJoint}};

std::vector<Case> Catalogue() {
  const std::string bad_scenario = "{dir}/s.yaml:";
  const std::string bad_joint = "{dir}/joint.yaml:";
  return {
      // ---- YAML config ---------------------------------------------------
      {"yaml_unknown_key",
       {{"s.yaml", ScenarioWith("duration_s: 1.0\n", "duration_s: 1.0\ndurations_s: 2.0\n")},
        {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "4: unknown key durations_s"}},
      {"yaml_unknown_nested_key",
       {{"s.yaml", Scenario()}, {"joint.yaml", kJoint + "  sigma3_nm_s_rad: 1.0\n"}},
       Compare(),
       2,
       {bad_joint + "11: unknown key friction.sigma3_nm_s_rad"}},
      {"yaml_duplicate_key",
       {{"s.yaml", ScenarioWith("duration_s: 1.0\n", "duration_s: 1.0\nduration_s: 2.0\n")},
        {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "4: duplicate key duration_s"}},
      {"yaml_missing_required_key",
       {{"s.yaml", ScenarioWith("duration_s: 1.0\n", "")}, {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario, "duration_s"}},
      {"yaml_wrong_type_word_for_number",
       {{"s.yaml", ScenarioWith("duration_s: 1.0", "duration_s: one")}, {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "3: duration_s = 'one' must be a number"}},
      {"yaml_wrong_type_quoted_number",
       {{"s.yaml", Scenario()},
        {"joint.yaml", JointWith("inertia_kg_m2: 0.02", "inertia_kg_m2: \"0.02\"")}},
       Compare(),
       2,
       {bad_joint + "1: inertia_kg_m2", "must be a number"}},
      {"yaml_wrong_type_list_for_number",
       {{"s.yaml", Scenario()},
        {"joint.yaml", JointWith("torque_limit_nm: 10.0", "torque_limit_nm: [10.0]")}},
       Compare(),
       2,
       {bad_joint + "2: torque_limit_nm", "must be a number"}},
      {"yaml_nan",
       {{"s.yaml", Scenario()}, {"joint.yaml", JointWith("coulomb_nm: 0.85", "coulomb_nm: .nan")}},
       Compare(),
       2,
       {bad_joint + "8: friction.coulomb_nm = nan must be finite"}},
      {"yaml_inf",
       {{"s.yaml", Scenario()},
        {"joint.yaml", JointWith("sigma0_nm_rad: 2000.0", "sigma0_nm_rad: .inf")}},
       Compare(),
       2,
       {bad_joint + "5: friction.sigma0_nm_rad = inf must be finite"}},
      {"yaml_negative_inertia",
       {{"s.yaml", Scenario()},
        {"joint.yaml", JointWith("inertia_kg_m2: 0.02", "inertia_kg_m2: -0.02")}},
       Compare(),
       2,
       {bad_joint + "1: inertia_kg_m2 = -0.02 must be > 0"}},
      {"yaml_static_below_coulomb",
       {{"s.yaml", Scenario()}, {"joint.yaml", JointWith("static_nm: 1.2", "static_nm: 0.5")}},
       Compare(),
       2,
       {bad_joint + "9: friction.static_nm = 0.5 must be >= friction.coulomb_nm = 0.85"}},
      {"yaml_zero_servo_period",
       {{"s.yaml", ScenarioWith("servo_period_s: 0.001", "servo_period_s: 0")},
        {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "2: servo_period_s = 0 must be > 0"}},
      {"yaml_no_lanes",
       {{"s.yaml", Scenario().substr(0, Scenario().find("lanes:")) + "lanes: []\n"},
        {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "6: lanes", "at least one"}},
      {"yaml_unknown_compensator_type",
       {{"s.yaml", ScenarioWith("    compensator: " + kConfigDir + "/compensators/pd.yaml",
                                "    compensator: {type: pid}")},
        {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario + "8: lanes[0].compensator.type = 'pid' must be one of: pd, pd-coulomb, "
                       "model, srwnn, torque-profile"}},
      {"yaml_syntax_error",
       {{"s.yaml", ScenarioWith("period_s: 0.5}", "period_s: 0.5")}, {"joint.yaml", kJoint}},
       Compare(),
       2,
       {bad_scenario, "YAML syntax error"}},
      {"yaml_empty_file", {{"s.yaml", ""}}, Compare(), 2, {"{dir}/s.yaml: the file is empty"}},
      {"yaml_missing_file", {}, Compare(), 2, {"--scenario", "{dir}/s.yaml"}},
      {"yaml_missing_referenced_file",
       {{"s.yaml", Scenario()}},
       Compare(),
       2,
       {bad_scenario + "4: joint: cannot open config file '{dir}/joint.yaml'",
        "No such file or directory"}},
      // Unreadable as root too: a directory where a file is expected (read()
      // fails with EISDIR), and a FIFO (open() would block forever).
      {"yaml_unreadable_directory",
       {{"s.yaml", Scenario()}, {"joint.yaml", kMakeDirectory}},
       Compare(),
       2,
       {bad_scenario + "4: joint: cannot read config file '{dir}/joint.yaml': is a directory"}},
      {"yaml_unreadable_fifo",
       {{"s.yaml", Scenario()}, {"joint.yaml", kMakeFifo}},
       Compare(),
       2,
       {bad_scenario + "4: joint: cannot read config file '{dir}/joint.yaml': not a regular file"}},
      {"yaml_bad_joint_file_for_excite",
       {{"joint.yaml", JointWith("inertia_kg_m2: 0.02", "inertia_kg_m2: 0")}},
       {"excite", "--joint", "{dir}/joint.yaml", "--out", "{out}"},
       2,
       {bad_joint + "1: inertia_kg_m2 = 0 must be > 0"}},
      {"cli_lane_not_in_scenario",
       kValidScenario,
       Joint({}, "nope"),
       2,
       {"--lane nope is not a lane of {dir}/s.yaml (pd)"}},
      // ---- QoS XML --------------------------------------------------------
      {"qos_malformed",
       {{"s.yaml", Scenario()},
        {"joint.yaml", kJoint},
        {"q.xml", "<dds><profiles><participant profile_name=\"x\">"}},
       Joint({"--qos", "{dir}/q.xml"}),
       2,
       {"QoS profile file '{dir}/q.xml' was rejected by Fast DDS"}},
      {"qos_unknown_profile",
       kValidScenario,
       Joint({"--qos", "{config}/qos/control_loop.xml", "--profile", "control_lop"}),
       2,
       {"unknown QoS profile 'control_lop_writer'", "{config}/qos/control_loop.xml"}},
      {"qos_missing_file",
       kValidScenario,
       Joint({"--qos", "{dir}/nope.xml"}),
       2,
       {"QoS profile file '{dir}/nope.xml' does not exist"}},
      {"qos_unreadable_directory",
       {{"s.yaml", Scenario()}, {"joint.yaml", kJoint}, {"q.xml", kMakeDirectory}},
       Joint({"--qos", "{dir}/q.xml"}),
       2,
       {"QoS profile file '{dir}/q.xml' is not a regular file"}},
      {"qos_empty_file",
       {{"s.yaml", Scenario()}, {"joint.yaml", kJoint}, {"q.xml", ""}},
       Joint({"--qos", "{dir}/q.xml"}),
       2,
       {"QoS profile file '{dir}/q.xml' is empty"}},
      // ---- CSV data for fit -------------------------------------------------
      {"csv_missing_column",
       {{"data.csv", Replace(LaneCsv(20), ",applied_torque_nm", "")}},
       Fit(),
       2,
       {"{dir}/data.csv:1: column 'applied_torque_nm': missing column"}},
      {"csv_unknown_column",
       {{"data.csv", Replace(LaneCsv(20), ",applied_torque_nm", ",applied_torque_Nm")}},
       Fit(),
       2,
       {"{dir}/data.csv:1: column 'applied_torque_Nm'"}},
      {"csv_non_numeric",
       {{"data.csv", LaneCsvWithLine(5, "0.003,0.01,0.0,0.0,abc,0.5")}},
       Fit(),
       2,
       {"{dir}/data.csv:5: column 'measured_position_rad'", "abc"}},
      {"csv_non_finite",
       {{"data.csv", LaneCsvWithLine(7, "0.005,0.01,0.0,0.0,0.0,inf")}},
       Fit(),
       2,
       {"{dir}/data.csv:7: column 'applied_torque_nm'", "inf"}},
      {"csv_nan",
       {{"data.csv", LaneCsvWithLine(3, "0.001,nan,0.0,0.0,0.0,0.5")}},
       Fit(),
       2,
       {"{dir}/data.csv:3: column 'desired_position_rad'", "nan"}},
      {"csv_non_monotonic_time",
       {{"data.csv", LaneCsvWithLine(10, "0.004,0.01,0.0,0.0,0.0,0.5")}},
       Fit(),
       2,
       {"{dir}/data.csv:10: column 'time_s'", "increase"}},
      {"csv_too_few_samples", {{"data.csv", LaneCsv(5)}}, Fit(), 2, {"{dir}/data.csv", "5", "10"}},
      {"csv_ragged_row",
       {{"data.csv", LaneCsvWithLine(4, "0.002,0.01,0.0")}},
       Fit(),
       2,
       {"{dir}/data.csv:4: column 'desired_acceleration_rad_s2': missing cell"}},
      {"csv_empty_cell",
       {{"data.csv", LaneCsvWithLine(6, "0.004,0.01,,0.0,0.0,0.5")}},
       Fit(),
       2,
       {"{dir}/data.csv:6: column 'desired_velocity_rad_s'"}},
      {"csv_missing_file", {}, Fit(), 2, {"--data", "{dir}/data.csv"}},
      {"csv_unreadable_fifo",
       {{"data.csv", kMakeFifo}},
       Fit(),
       2,
       {"cannot read data file '{dir}/data.csv': not a regular file"}},
      // ---- drive logs for fit --columns ---------------------------------------
      {"drivelog_missing_column",
       {{"log.csv", Replace(DriveLog(), "tau_mNm", "torque")}},
       FitDriveLog(),
       2,
       {"{dir}/log.csv:1: column 'tau_mNm': missing column (--columns torque=tau_mNm; the header "
        "has t, state, pos_deg, torque)"}},
      {"drivelog_non_numeric",
       {{"log.csv", DriveLog(7, "0.005,OP,1.5,12O.0")}},
       FitDriveLog(),
       2,
       {"{dir}/log.csv:7: column 'tau_mNm': '12O.0' is not a number"}},
      {"drivelog_time_backwards",
       {{"log.csv", DriveLog(12, "0.002,OP,1.0,300.0")}},
       FitDriveLog(),
       2,
       {"{dir}/log.csv:12: column 't': 0.002 does not come after the previous row's 0.009"}},
      {"drivelog_constant_torque",
       {{"log.csv",
         [] {
           std::string text = "t,state,pos_deg,tau_mNm\n";
           for (int i = 0; i < 100; ++i) text += std::to_string(i * 0.001) + ",OP,0.0,250\n";
           return text;
         }()}},
       FitDriveLog(),
       2,
       {"{dir}/log.csv:2: column 'tau_mNm': the torque is constant (250 in all 100 rows)"}},
      {"drivelog_degrees_declared_as_rad",
       {{"log.csv", DriveLog()}},
       FitDriveLog("position=rad,torque=mNm"),
       2,
       {"column 'pos_deg': speed ", "(position=rad) is implausible for a joint (> 20 rad/s)"}},
      {"drivelog_unknown_unit",
       {{"log.csv", DriveLog()}},
       FitDriveLog("position=grad,torque=mNm"),
       2,
       {"--units position=grad: must be rad, deg or counts:N (N counts per revolution)"}},
      // ---- command line -----------------------------------------------------
      {"cli_unknown_subcommand", {}, {"frobnicate"}, 2, {"unknown subcommand 'frobnicate'"}},
      {"cli_unknown_flag",
       kValidScenario,
       {"compare", "--scenario", "{dir}/s.yaml", "--out", "{out}", "--frobnicate"},
       2,
       {"--frobnicate"}},
      {"cli_missing_required_option",
       {},
       {"compare", "--out", "{out}"},
       2,
       {"--scenario is required"}},
      {"cli_bad_number",
       kValidScenario,
       {"compare", "--scenario", "{dir}/s.yaml", "--out", "{out}", "--timeout", "ten"},
       2,
       {"--timeout: 'ten' is not a number"}},
      {"cli_number_with_unit",
       kValidScenario,
       Joint({"--duration", "5s"}),
       2,
       {"--duration: '5s' is not a number"}},
      {"cli_negative_number",
       kValidScenario,
       Joint({"--command-timeout-ms", "-20"}),
       2,
       {"--command-timeout-ms: -20 must be > 0"}},
      {"fit_negative_stiffness",
       {{"data.csv", LaneCsv(20)}},
       [] {
         std::vector<std::string> a = Fit();
         a.insert(a.end(), {"--stiffness-nm-rad", "-1"});
         return a;
       }(),
       2,
       {"--stiffness-nm-rad: -1 must be >= 0"}},
      {"fit_gravity_not_a_number",
       {{"data.csv", LaneCsv(20)}},
       [] {
         std::vector<std::string> a = Fit();
         a.insert(a.end(), {"--gravity-nm", "nan"});
         return a;
       }(),
       2,
       {"--gravity-nm: 'nan' is not a number"}},
      {"cli_number_out_of_range",
       kValidScenario,
       Joint({"--domain", "999"}),
       2,
       {"--domain", "999"}},
      {"cli_value_not_in_set",
       kValidScenario,
       {"compare", "--scenario", "{dir}/s.yaml", "--out", "{out}", "--transport", "carrier-pigeon"},
       2,
       {"--transport: carrier-pigeon not in {inproc,dds-lockstep,dds-realtime}"}},
      {"cli_bad_log_level",
       {},
       {"--log-level", "loud", "compare", "--scenario", "{dir}/s.yaml", "--out", "{out}"},
       2,
       {"--log-level", "loud"}},
  };
}

std::string Expand(std::string text, const fs::path& dir, std::uint32_t domain) {
  const std::vector<std::pair<std::string, std::string>> vars = {
      {"{dir}", dir.string()},
      {"{out}", (dir / "out").string()},
      {"{config}", kConfigDir},
      {"{domain}", std::to_string(domain)}};
  for (const auto& [name, value] : vars) {
    for (std::size_t at = text.find(name); at != std::string::npos;
         at = text.find(name, at + value.size())) {
      text.replace(at, name.size(), value);
    }
  }
  return text;
}

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("stiction_bad_input_" + std::to_string(::getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_P(BadInput, IsRefusedWithOneLineAndNothingWritten) {
  const Case& c = GetParam();
  const std::uint32_t domain = dds::PidBasedDomainId(7);
  for (const auto& [name, content] : c.files) {
    const fs::path path = dir_ / name;
    if (content == kMakeDirectory) {
      fs::create_directories(path);
    } else if (content == kMakeFifo) {
      ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0) << path;
    } else {
      WriteFile(path, Expand(content, dir_, domain));
    }
  }
  std::vector<std::string> args;
  for (const std::string& arg : c.args) args.push_back(Expand(arg, dir_, domain));

  // Bounded: a case that blocks (a FIFO opened for reading) fails on the
  // timeout's exit code 124.
  const RunResult run = RunProgram(kBinary, dir_, args, 30);
  EXPECT_EQ(run.exit_code, c.exit_code) << run.err;

  std::vector<std::string> error_lines;
  for (const std::string& line : Lines(run.err)) {
    if (line.rfind("stiction: error: ", 0) == 0) error_lines.push_back(line);
  }
  ASSERT_EQ(error_lines.size(), 1u) << "stderr:\n" << run.err << "stdout:\n" << run.out;
  // In the XML report (--gtest_output=xml): what the user saw.
  ::testing::Test::RecordProperty("error_line", error_lines[0]);
  for (const std::string& message : c.messages) {
    EXPECT_THAT(error_lines[0], HasSubstr(Expand(message, dir_, domain)));
  }
  EXPECT_THAT(run.err, ::testing::Not(HasSubstr("terminate called")));
  EXPECT_THAT(run.err, ::testing::Not(HasSubstr("Sanitizer")));

  // Nothing complete was written: the output directory is absent or empty.
  const fs::path out = dir_ / "out";
  if (fs::exists(out)) {
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
      ADD_FAILURE() << "unexpected output " << entry.path();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return param.param.name;
                         });

TEST(BadInputCatalogue, HasAtLeastThirtyDistinctCases) {
  const std::vector<Case> cases = Catalogue();
  std::set<std::string> names;
  for (const Case& c : cases) names.insert(c.name);
  EXPECT_EQ(names.size(), cases.size()) << "case names must be unique";
  EXPECT_GE(cases.size(), 30u);
}

}  // namespace
}  // namespace stiction::cli
