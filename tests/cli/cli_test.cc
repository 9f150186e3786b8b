// Tests of the `stiction` command as a user runs it: the real binary, real
// files, exit codes and what lands on stdout, stderr and in the output folder.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.h"
#include "temp_dir.h"

namespace stiction::cli {
namespace {

using namespace ::stiction::cli::test_support;  // NOLINT: test helpers

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::StartsWith;

const std::string kBinary = STICTION_BINARY;
const std::string kConfigDir = STICTION_CONFIG_DIR;

// The paper scenario shortened to 7 s, with one lane (pd) and absolute paths to
// the shipped joint and PD files so that it can live anywhere.
std::string ShortPaperScenario() {
  const std::string paper = ReadFile(kConfigDir + "/scenarios/paper.yaml");
  std::string out;
  for (const std::string& line : Lines(paper)) {
    if (line.rfind("lanes:", 0) == 0) break;
    if (line.rfind("duration_s:", 0) == 0) {
      out += "duration_s: 7.0\n";
    } else if (line.rfind("joint:", 0) == 0) {
      out += "joint: " + kConfigDir + "/joints/nominal.yaml\n";
    } else {
      out += line + "\n";
    }
  }
  return out + "lanes:\n  - name: pd\n    compensator: " + kConfigDir + "/compensators/pd.yaml\n";
}

class Cli : public ::stiction::test_support::TempDirTest {
 protected:
  // Runs `stiction ARGS...` (at most 60 s) and collects its exit code and output.
  RunResult Run(const std::vector<std::string>& args) const {
    return RunProgram(kBinary, dir_, args, 60);
  }

  // The error line of a failed run: exactly one line, "stiction: error: ...".
  static void ExpectOneErrorLine(const RunResult& run) {
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_THAT(run.err, StartsWith("stiction: error: "));
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_EQ(run.err.back(), '\n');
    EXPECT_THAT(run.err, ::testing::Not(HasSubstr("terminate")));
    EXPECT_EQ(run.out, "");
  }

  // Nothing a successful run writes is in `out_dir` (which may not exist).
  static void ExpectNoOutputs(const fs::path& out_dir) {
    if (!fs::exists(out_dir)) return;
    for (const auto& entry : fs::directory_iterator(out_dir)) {
      ADD_FAILURE() << "unexpected output " << entry.path();
    }
  }
};

TEST_F(Cli, CompareWithBadScenarioFailsBeforeWritingAnything) {
  const std::string scenario =
      Write("bad.yaml",
            "name: bad\nservo_period_s: 0.001\nduration_s: 7.0\n"
            "joint:\n  inertia_kg_m2: 0.02\n  torque_limit_nm: 10.0\n"
            "  friction:\n    model: coulomb-viscous\n    coulomb_nm: 0.85\n"
            "    sigma2_nm_s_rad: 0.3\n    sigma3_nm_s_rad: 1.0\n"
            "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\n"
            "lanes:\n  - name: pd\n    compensator: " +
                kConfigDir + "/compensators/pd.yaml\n");
  const fs::path out_dir = dir_ / "out";
  const RunResult run = Run({"compare", "--scenario", scenario, "--out", out_dir.string()});
  ExpectOneErrorLine(run);
  EXPECT_EQ(run.err,
            "stiction: error: " + scenario + ":11: unknown key joint.friction.sigma3_nm_s_rad\n");
  ExpectNoOutputs(out_dir);
}

TEST_F(Cli, CompareWithOutOfRangeValueNamesFileKeyAndConstraint) {
  const std::string yaml = ShortPaperScenario();
  const std::string scenario =
      Write("bad.yaml", yaml.substr(0, yaml.find("servo_period_s:")) + "servo_period_s: -0.001" +
                            yaml.substr(yaml.find('\n', yaml.find("servo_period_s:"))));
  const fs::path out_dir = dir_ / "out";
  const RunResult run = Run({"compare", "--scenario", scenario, "--out", out_dir.string()});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, StartsWith("stiction: error: " + scenario + ":"));
  EXPECT_THAT(run.err, ::testing::EndsWith(": servo_period_s = -0.001 must be > 0\n"));
  ExpectNoOutputs(out_dir);
}

TEST_F(Cli, CompareWithMissingScenarioNamesThePath) {
  const std::string scenario = (dir_ / "no_such_scenario.yaml").string();
  const fs::path out_dir = dir_ / "out";
  const RunResult run = Run({"compare", "--scenario", scenario, "--out", out_dir.string()});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr(scenario));
  ExpectNoOutputs(out_dir);
}

TEST_F(Cli, CompareWithDirectoryAsScenarioNamesThePath) {
  const fs::path scenario = dir_ / "scenarios";
  fs::create_directories(scenario);
  const fs::path out_dir = dir_ / "out";
  const RunResult run =
      Run({"compare", "--scenario", scenario.string(), "--out", out_dir.string()});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr(scenario.string()));
  ExpectNoOutputs(out_dir);
}

TEST_F(Cli, CompareWithUnavailableTransportFails) {
  const std::string scenario = Write("short.yaml", ShortPaperScenario());
  const fs::path out_dir = dir_ / "out";
  const RunResult run = Run({"compare", "--scenario", scenario, "--transport", "carrier-pigeon",
                             "--out", out_dir.string()});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err,
              HasSubstr("--transport: carrier-pigeon not in {inproc,dds-lockstep,dds-realtime}"));
  ExpectNoOutputs(out_dir);
}

TEST_F(Cli, UnknownSubcommandFails) {
  const RunResult run = Run({"frobnicate"});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("unknown subcommand 'frobnicate'"));
}

TEST_F(Cli, NoSubcommandFails) {
  const RunResult run = Run({});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("subcommand"));
}

TEST_F(Cli, UnknownFlagFailsNamingIt) {
  const std::string scenario = Write("short.yaml", ShortPaperScenario());
  const RunResult run = Run({"compare", "--scenario", scenario, "--frobnicate"});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("--frobnicate"));
}

TEST_F(Cli, CompareWithoutScenarioFails) {
  const RunResult run = Run({"compare", "--out", (dir_ / "out").string()});
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("--scenario is required"));
  ExpectNoOutputs(dir_ / "out");
}

TEST_F(Cli, VersionPrintsNameAndVersion) {
  const RunResult run = Run({"--version"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, MatchesRegex("stiction [0-9]+\\.[0-9]+\\.[0-9]+\n"));
}

TEST_F(Cli, CompareHelpShowsAnExample) {
  const RunResult run = Run({"compare", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, HasSubstr("Example"));
  EXPECT_THAT(run.out, HasSubstr("stiction compare --scenario "));
  EXPECT_THAT(run.out, HasSubstr("--out"));
}

// Bad ROS 2 mirror options are bad input: one line naming the option and the
// value, exit 2, before any DDS entity exists.
TEST_F(Cli, JointWithBadRosMirrorOptionsFailsBeforeStarting) {
  const std::string scenario = Write("short.yaml", ShortPaperScenario());
  const std::vector<std::string> joint = {"joint", "--config",          scenario, "--lane",
                                          "pd",    "--startup-timeout", "1"};
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = joint;
    args.insert(args.end(), extra.begin(), extra.end());
    return Run(args);
  };
  {
    const RunResult r = run({"--ros-rate-hz", "2000"});
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("--ros-rate-hz = 2000"));
    EXPECT_THAT(r.err, HasSubstr("must be <= the servo rate 1000"));
  }
  {
    const RunResult r = run({"--ros-rate-hz=-5"});
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("--ros-rate-hz = -5"));
  }
  {
    const RunResult r = run({"--ros-profile", "nope"});
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("unknown QoS profile 'nope_writer'"));
    EXPECT_THAT(r.err, HasSubstr("ros2_mirror.xml"));
  }
  {
    const RunResult r = run({"--ros-topic", ""});
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("--ros-topic must not be empty"));
  }
}

// The ROS 2 controller library names its fields (ros.joint_names,
// joint_names); the command reports them as the flags that set them.
TEST_F(Cli, ControlWithBadRosJointNamesNamesTheFlag) {
  const std::string scenario =
      Write("two.yaml", ShortPaperScenario() + "  - name: pd2\n    compensator: " + kConfigDir +
                            "/compensators/pd.yaml\n");
  const auto run = [&](const std::string& names) {
    return Run({"control", "--interface", "ros2", "--config", scenario, "--lanes", "pd,pd2",
                "--ros-joint-names", names, "--startup-timeout", "1"});
  };
  {
    const RunResult r = run("a,b,c");
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("--ros-joint-names: 3 name(s) for 2 lane(s)"));
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("ros.joint_names")));
  }
  {
    const RunResult r = run("a,a");
    ExpectOneErrorLine(r);
    EXPECT_THAT(r.err, HasSubstr("--ros-joint-names: joint a is named twice"));
  }
}

// Every subcommand's --help exits 0 and shows an example of itself: a line
// "Example:" (or "Examples:") followed by an indented `stiction <subcommand>`.
TEST_F(Cli, EverySubcommandHelpShowsAnExampleOfItself) {
  const std::vector<std::vector<std::string>> commands = {
      {},        {"compare"}, {"joint"}, {"control"},          {"record"},
      {"bench"}, {"excite"},  {"fit"},   {"bench", "latency"},
  };
  for (const std::vector<std::string>& command : commands) {
    std::vector<std::string> args = command;
    args.push_back("--help");
    std::string name = "stiction";
    for (const std::string& word : command) name += " " + word;
    SCOPED_TRACE(name);
    const RunResult run = Run(args);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    const std::vector<std::string> lines = Lines(run.out);
    bool example = false;
    bool after_example_line = false;
    for (const std::string& line : lines) {
      if (after_example_line && line.rfind("  " + name + " ", 0) == 0) example = true;
      if (line.find("Example") != std::string::npos) after_example_line = true;
    }
    EXPECT_TRUE(example) << "no 'Example' line followed by '  " << name << " ...' in:\n" << run.out;
  }
}

TEST_F(Cli, CompareShortPaperRunWritesReport) {
  const std::string scenario = Write("short.yaml", ShortPaperScenario());
  const fs::path out_dir = dir_ / "out";
  const RunResult run = Run({"compare", "--scenario", scenario, "--out", out_dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;

  // The Markdown table on stdout, one row per lane.
  const std::vector<std::string> table = Lines(run.out);
  ASSERT_GE(table.size(), 3u) << run.out;
  EXPECT_THAT(table[0], StartsWith("| lane | compensator | peak error [rad] |"));
  EXPECT_THAT(table[1], StartsWith("|---|"));
  EXPECT_THAT(table[2], StartsWith("| pd | pd | "));

  // report.json: DESIGN.md's stable fields.
  ASSERT_TRUE(fs::exists(out_dir / "report.json"));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(out_dir / "report.json"));
  EXPECT_EQ(report.at("scenario"), "paper");
  EXPECT_EQ(report.at("transport"), "inproc");
  EXPECT_DOUBLE_EQ(report.at("servo_period_s").get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(report.at("duration_s").get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(report.at("steady_state_from_s").get<double>(), 6.0);
  ASSERT_TRUE(report.at("lanes").is_array());
  ASSERT_EQ(report["lanes"].size(), 1u);
  const nlohmann::json& lane = report["lanes"][0];
  EXPECT_EQ(lane.at("compensator"), "pd");
  for (const char* key : {"peak_error_rad", "rms_error_rad", "peak_torque_nm", "rms_torque_nm"}) {
    ASSERT_TRUE(lane.at(key).is_number()) << key;
    const double value = lane[key].get<double>();
    EXPECT_TRUE(std::isfinite(value) && value > 0.0) << key << " = " << value;
  }
  EXPECT_LE(lane["rms_error_rad"].get<double>(), lane["peak_error_rad"].get<double>());
  EXPECT_LE(lane["rms_torque_nm"].get<double>(), lane["peak_torque_nm"].get<double>());
  ASSERT_TRUE(lane.contains("max_weight_norm"));
  EXPECT_TRUE(lane["max_weight_norm"].is_null());

  // report.md holds the same table.
  ASSERT_TRUE(fs::exists(out_dir / "report.md"));
  EXPECT_THAT(ReadFile(out_dir / "report.md"), HasSubstr(table[2]));

  // pd.csv: time first, one row per servo cycle (7 s / 1 ms) after the header.
  ASSERT_TRUE(fs::exists(out_dir / "pd.csv"));
  const std::vector<std::string> csv = Lines(ReadFile(out_dir / "pd.csv"));
  ASSERT_FALSE(csv.empty());
  EXPECT_THAT(csv[0], StartsWith("time_s,"));
  EXPECT_EQ(csv.size(), 7000u + 1u);
  EXPECT_THAT(csv[1], StartsWith("0,"));

  for (const auto& entry : fs::directory_iterator(out_dir)) {
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  }
}

// --joint: the scenario on another joint (a twin from `fit --joint-out`). The
// run is exactly that of the scenario rewritten with that joint, which is
// written beside the report; a bad joint file stops it before anything is written.
TEST_F(Cli, CompareOnAnotherJointRunsTheScenarioOnThatJoint) {
  const std::string scenario = Write("short.yaml", ShortPaperScenario());
  std::string heavy = ReadFile(kConfigDir + "/joints/nominal.yaml");
  const std::string inertia = "inertia_kg_m2: 0.02";
  ASSERT_NE(heavy.find(inertia), std::string::npos);
  heavy.replace(heavy.find(inertia), inertia.size(), "inertia_kg_m2: 0.05");
  const std::string joint = Write("heavy.yaml", heavy);
  const fs::path on_joint = dir_ / "on_joint";
  const RunResult run =
      Run({"compare", "--scenario", scenario, "--joint", joint, "--out", on_joint.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(fs::exists(on_joint / "scenario.yaml"));
  EXPECT_THAT(ReadFile(on_joint / "scenario.yaml"), HasSubstr("heavy.yaml"));

  std::string by_hand = ShortPaperScenario();
  const std::string nominal = "joint: " + kConfigDir + "/joints/nominal.yaml";
  by_hand.replace(by_hand.find(nominal), nominal.size(), "joint: " + joint);
  const fs::path written = dir_ / "by_hand";
  ASSERT_EQ(
      Run({"compare", "--scenario", Write("by_hand.yaml", by_hand), "--out", written.string()})
          .exit_code,
      0);
  const fs::path plain = dir_ / "plain";
  ASSERT_EQ(Run({"compare", "--scenario", scenario, "--out", plain.string()}).exit_code, 0);
  EXPECT_EQ(ReadFile(on_joint / "pd.csv"), ReadFile(written / "pd.csv"));
  EXPECT_NE(ReadFile(on_joint / "pd.csv"), ReadFile(plain / "pd.csv"));

  heavy.replace(heavy.find("inertia_kg_m2: 0.05"), 19, "inertia_kg_m2: -0.05");
  const fs::path refused = dir_ / "refused";
  const RunResult bad = Run({"compare", "--scenario", scenario, "--joint", Write("bad.yaml", heavy),
                             "--out", refused.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:"));
  EXPECT_THAT(bad.err, HasSubstr(": inertia_kg_m2 = -0.05 must be > 0"));
  EXPECT_FALSE(fs::exists(refused));
}

// ---- the fit directory: --fit-dir, else STICTION_FIT_DIR, else out/identification -------

class FitDirCli : public Cli {
 protected:
  // `stiction ARGS...` with dir_ as the working directory and STICTION_FIT_DIR
  // set to `fit_dir_env` (unset if empty).
  RunResult RunIn(const std::vector<std::string>& args, const std::string& fit_dir_env) const {
    std::string script = "cd " + ShellQuote(dir_.string()) + " && exec env " +
                         (fit_dir_env.empty() ? std::string("-u STICTION_FIT_DIR")
                                              : "STICTION_FIT_DIR=" + ShellQuote(fit_dir_env)) +
                         " " + ShellQuote(kBinary);
    for (const std::string& arg : args) script += " " + ShellQuote(arg);
    return RunProgram("sh", dir_, {"-c", script}, 60);
  }
  // The fixture's fitted_lugre.yaml copied into dir_/`sub`; returns that directory.
  std::string FitsIn(const std::string& sub) const {
    fs::create_directories(dir_ / sub);
    fs::copy_file(std::string(STICTION_FIXTURE_FIT_DIR) + "/fitted_lugre.yaml",
                  dir_ / sub / "fitted_lugre.yaml", fs::copy_options::overwrite_existing);
    return (dir_ / sub).string();
  }
  // The short paper scenario with the shipped model lane (`fit: fitted_lugre.yaml`).
  std::string ModelScenario() const {
    return Write("model.yaml", ShortPaperScenario() + "  - name: model\n    compensator: " +
                                   kConfigDir + "/compensators/model_lugre.yaml\n");
  }
  // Runs compare on ModelScenario() and expects both lanes in the report.
  void ExpectRuns(std::vector<std::string> extra, const std::string& fit_dir_env) const {
    std::vector<std::string> args = {"compare", "--scenario", ModelScenario(), "--out",
                                     (dir_ / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult run = RunIn(args, fit_dir_env);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(ReadFile(dir_ / "out" / "report.json"), HasSubstr("\"model\""));
    fs::remove_all(dir_ / "out");
  }
};

// A fresh checkout has no fits: the paper scenario says in one line what to run.
TEST_F(FitDirCli, PaperWithoutFitsSaysWhatToRunFirst) {
  const RunResult run = RunIn({"compare", "--scenario", kConfigDir + "/scenarios/paper.yaml",
                               "--out", (dir_ / "out").string()},
                              "");
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("paper.yaml:"));
  EXPECT_THAT(run.err, HasSubstr("model_lugre.yaml:25: fit = 'fitted_lugre.yaml': the fitted "
                                 "friction file out/identification/fitted_lugre.yaml does not "
                                 "exist yet (fit directory out/identification)"));
  EXPECT_THAT(run.err, HasSubstr("make it with scripts/identify.sh"));
  EXPECT_THAT(run.err, HasSubstr("`stiction excite --experiment all --out out/identification && "
                                 "stiction fit --data out/identification/velocity_sweep.csv "
                                 "--data out/identification/presliding.csv --model lugre --out "
                                 "out/identification/fitted_lugre.yaml`"));
  EXPECT_THAT(run.err, HasSubstr("give --fit-dir DIR (or STICTION_FIT_DIR)"));
  ExpectNoOutputs(dir_ / "out");
}

TEST_F(FitDirCli, FlagBeatsEnvironmentBeatsDefault) {
  const std::string fits = FitsIn("fits");
  ExpectRuns({"--fit-dir", fits}, "");
  ExpectRuns({}, fits);
  ExpectRuns({"--fit-dir", fits}, "/nonexistent");
  FitsIn("out/identification");
  ExpectRuns({}, "");

  const RunResult run = RunIn({"compare", "--scenario", ModelScenario(), "--out",
                               (dir_ / "out").string(), "--fit-dir", "/nonexistent"},
                              fits);
  ExpectOneErrorLine(run);
  EXPECT_THAT(run.err, HasSubstr("the fitted friction file /nonexistent/fitted_lugre.yaml does "
                                 "not exist yet"));
}

}  // namespace
}  // namespace stiction::cli
