// Integration tests of the DDS participants (issue "DDS participants").
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli/cli_test_support.h"
#include "../support/realtime_host.h"
#include "node_test_support.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/io/csv_table.h"

namespace stiction {
namespace {

namespace fs = std::filesystem;
using nodetest::kConfig;
using nodetest::StateProbe;
using nodetest::WaitForState;

class Nodes : public nodetest::NodeTest {};

// The headline property of lockstep: a run over DDS, one process per
// participant, reproduces the in-process run sample for sample.
TEST_F(Nodes, LockstepOverDdsEqualsInProcess) {
  const std::string scenario = Scenario(3.0, Lane("pd", "pd.yaml") + Lane("srwnn", "srwnn.yaml"));
  const fs::path inproc = dir_ / "inproc";
  const fs::path dds = dir_ / "dds";
  ASSERT_EQ(RunCommand({"compare", "--scenario", scenario, "--out", inproc.string()}, "inproc",
                       std::chrono::seconds(60)),
            0)
      << Log("inproc");
  ASSERT_EQ(RunCommand({"compare", "--scenario", scenario, "--out", dds.string(), "--transport",
                        "dds-lockstep", "--domain", std::to_string(domain_), "--timeout", "120"},
                       "dds", std::chrono::seconds(150)),
            0)
      << Log("dds");
  for (const std::string lane : {"pd", "srwnn"}) {
    SCOPED_TRACE(lane);
    const io::CsvTable a = io::ReadCsvTable((inproc / (lane + ".csv")).string());
    const io::CsvTable b = io::ReadCsvTable((dds / (lane + ".csv")).string());
    ASSERT_EQ(a.columns, b.columns);
    ASSERT_EQ(a.rows.size(), 3000u);
    ASSERT_EQ(b.rows.size(), a.rows.size());
    EXPECT_LE(cli::test_support::MaxAbsDifference(a, b), 1e-12);
  }
  // One joint process and one controller process carry both lanes; the ROS 2
  // mirror is on ROS 2's /joint_states, not on the run's suffixed topics:
  // `ros2 topic echo /joint_states` sees the compare's lanes.
  EXPECT_NE(cli::test_support::ReadFile(dds / "logs" / "joint.log")
                .find("2 lanes (pd, srwnn): ROS 2 mirror on rt/joint_states at "),
            std::string::npos);
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(dds / "report.json"));
  EXPECT_EQ(report.at("transport"), "dds-lockstep");
  EXPECT_EQ(report.at("processes"), 3) << "a recorder, one joint and one controller process";
  for (const nlohmann::json& lane : report.at("lanes")) {
    SCOPED_TRACE(lane.at("name").get<std::string>());
    const nlohmann::json& t = lane.at("transport");
    EXPECT_EQ(t.at("cycles"), 3000);
    EXPECT_EQ(t.at("applied"), 3000) << "lockstep applies every answer";
    EXPECT_EQ(t.at("missing"), 0);
    EXPECT_EQ(t.at("rejected"), 0);
    EXPECT_EQ(t.at("safe_state_entries"), 0);
  }
  EXPECT_NE(cli::test_support::ReadFile(dds / "report.md").find("| pd | 3000 | 3000 | 0 | 0 | 0 |"),
            std::string::npos);
}

TEST_F(Nodes, RealtimeLoopReportsLateAndMissingCounts) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string scenario = Scenario(5.0, Lane("pd", "pd_robust.yaml"));
  const std::string stats = (dir_ / "stats.json").string();
  const std::vector<std::string> common = {
      "--config",       scenario, "--lane", "pd", "--domain", std::to_string(domain_),
      "--topic-suffix", suffix_};
  std::vector<std::string> joint = {"joint", "--mode", "realtime", "--stats", stats};
  joint.insert(joint.end(), common.begin(), common.end());
  std::vector<std::string> control = {"control", "--mode", "realtime", "--idle-exit", "5"};
  control.insert(control.end(), common.begin(), common.end());
  group_.Start("joint", Node(joint), (dir_ / "joint.log").string());
  group_.Start("control", Node(control), (dir_ / "control.log").string());
  auto status = WaitAll(std::chrono::seconds(60));
  ASSERT_EQ(status["joint"], 0) << Log("joint");
  EXPECT_EQ(status["control"], 0) << Log("control");
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j.at("mode"), "realtime");
  EXPECT_EQ(j.at("cycles"), 5000);
  EXPECT_TRUE(j.at("completed").get<bool>());
  // The counts are reported (no timing threshold: the machine is shared).
  for (const char* key : {"late_commands", "missing_commands", "rejected_commands", "late_cycles",
                          "applied_commands"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j.at("applied_commands").get<std::uint64_t>(), 0u);
  EXPECT_NE(Log("joint").find("late"), std::string::npos);
}

// The loop profiles offer no deadline QoS (config/qos/control_loop.xml): the
// safe state comes from the joint's own command timeout (and the liveliness
// lease), not from a missed deadline.
TEST_F(Nodes, KilledControllerPutsJointInSafeStateWithinCommandTimeout) {
  STICTION_REQUIRE_REALTIME_HOST();
  dds::LoadQosProfiles(kConfig + "/qos/control_loop.xml");
  // pd_robust: the paper gains sit at the discrete stability edge and a late
  // command on a loaded machine makes them oscillate (see pd_robust.yaml).
  const std::string scenario = Scenario(60.0, Lane("pd", "pd_robust.yaml"));
  const std::vector<std::string> common = {
      "--config",       scenario, "--lane", "pd", "--domain", std::to_string(domain_),
      "--topic-suffix", suffix_};
  const int timeout_ms = 20;
  std::vector<std::string> joint = {"joint",
                                    "--mode",
                                    "realtime",
                                    "--command-timeout-ms",
                                    std::to_string(timeout_ms),
                                    "--state-readers",
                                    "2",
                                    "--stats",
                                    (dir_ / "stats.json").string()};
  joint.insert(joint.end(), common.begin(), common.end());
  std::vector<std::string> control = {"control", "--mode", "realtime"};
  control.insert(control.end(), common.begin(), common.end());
  StateProbe probe(domain_, "pd", suffix_);
  group_.Start("joint", Node(joint), (dir_ / "joint.log").string());
  group_.Start("control", Node(control), (dir_ / "control.log").string());

  wire::JointState s;
  ASSERT_TRUE(WaitForState(probe, s, std::chrono::seconds(30),
                           [](const wire::JointState& x) {
                             return x.sequence() > 1000 &&
                                    (x.fault_flags() & wire::kFaultSafeState) == 0;
                           }))
      << "joint never armed\n"
      << Log("joint");

  ASSERT_TRUE(group_.Signal("control", SIGKILL));
  ASSERT_TRUE(WaitForState(probe, s, std::chrono::seconds(10), [](const wire::JointState& x) {
    return (x.fault_flags() & wire::kFaultSafeState) != 0;
  })) << Log("joint");
  // In real time a cycle is a servo period: from the last applied command to
  // the first safe state, at most the command timeout plus one servo period
  // (plus the cycle the last command was applied in).
  const std::uint64_t safe_at = s.sequence();
  const std::uint64_t applied = s.applied_commands();
  EXPECT_NE(s.fault_flags() & wire::kFaultControllerLost, 0u);
  EXPECT_DOUBLE_EQ(s.applied_torque_nm(), 0.0) << "safe state applies zero torque";

  // Find how many cycles the joint kept applying: the cycle of the last
  // applied command is where applied_commands stopped growing.
  const fs::path log = dir_ / "joint.log";
  ASSERT_TRUE(WaitForState(probe, s, std::chrono::seconds(10), [&](const wire::JointState& x) {
    return x.sequence() > safe_at + 200;  // the joint keeps running
  }));
  EXPECT_EQ(s.applied_commands(), applied) << "no command applied after the controller died";
  EXPECT_NE(s.fault_flags() & wire::kFaultSafeState, 0u);
  EXPECT_EQ(s.applied_torque_nm(), 0.0);
  const std::string text = Log("joint");
  EXPECT_NE(text.find("SAFE STATE"), std::string::npos) << text;
  EXPECT_EQ(text.find("deadline missed"), std::string::npos)
      << "no deadline QoS on the loop profiles, so none can be missed\n"
      << text;
  // "no valid command for X ms": X ≤ timeout + one period (+1 ms granularity).
  const std::size_t at = text.find("no valid command for ");
  ASSERT_NE(at, std::string::npos);
  const double silent_ms = std::stod(text.substr(at + 21));

  ASSERT_TRUE(group_.Signal("joint", SIGTERM));
  auto status = WaitAll(std::chrono::seconds(20));
  EXPECT_EQ(status["joint"], 0) << "the joint exits cleanly on SIGTERM\n" << Log("joint");
  // The check runs once per tick: a late wake-up delays it by its lateness.
  // The bound takes this run's own largest wake-up lateness (the joint's
  // --stats), not a guess: a fixed 22 ms failed a clean CI run at 22.7 ms,
  // and instrumented builds wake several ms late (23.6 ms once under ASan).
  const nlohmann::json stats = nlohmann::json::parse(std::ifstream(dir_ / "stats.json"));
  const double lateness_ms = stats.at("max_wakeup_lateness_us").get<double>() * 1e-3;
  EXPECT_LE(silent_ms, timeout_ms + 1.0 + 1.0 + lateness_ms)
      << text.substr(at, 80) << " (largest wake-up lateness " << lateness_ms << " ms)";
  std::printf(
      "[ measured ] safe state %.1f ms after the last command (timeout %d ms, largest "
      "wake-up lateness %.3f ms)\n",
      silent_ms, timeout_ms, lateness_ms);
}

TEST_F(Nodes, IncompatibleQosIsDetectedAndLoggedWithoutHanging) {
  // A controller whose writers offer best effort against the joint's reliable
  // reader: the match is refused; the joint must say so and stop, not hang.
  std::string xml;
  {
    std::ifstream in(kConfig + "/qos/control_loop.xml");
    xml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string writer_start = "<data_writer profile_name=\"control_loop_writer\">";
  std::size_t w = xml.find(writer_start);
  ASSERT_NE(w, std::string::npos);
  const std::size_t kind = xml.find("<kind>RELIABLE</kind>", w);
  ASSERT_NE(kind, std::string::npos);
  xml.replace(kind, std::string("<kind>RELIABLE</kind>").size(), "<kind>BEST_EFFORT</kind>");
  // Distinct profile names: the prefix "besteffort" selects them.
  for (const std::string from :
       {"control_loop_participant", "control_loop_writer", "control_loop_reader"}) {
    std::size_t p;
    while ((p = xml.find("\"" + from + "\"")) != std::string::npos) {
      xml.replace(p + 1, from.size(),
                  "besteffort" + from.substr(std::string("control_loop").size()));
    }
  }
  const std::string qos = (dir_ / "besteffort.xml").string();
  std::ofstream(qos) << xml;

  const std::string scenario = Scenario(5.0, Lane("pd", "pd.yaml"));
  const std::vector<std::string> common = {
      "--config",       scenario, "--lane", "pd", "--domain", std::to_string(domain_),
      "--topic-suffix", suffix_};
  std::vector<std::string> joint = {"joint", "--startup-timeout", "20"};
  joint.insert(joint.end(), common.begin(), common.end());
  std::vector<std::string> control = {"control",    "--qos",       qos, "--profile",
                                      "besteffort", "--idle-exit", "3", "--startup-timeout",
                                      "10"};
  control.insert(control.end(), common.begin(), common.end());
  const auto start = std::chrono::steady_clock::now();
  group_.Start("joint", Node(joint), (dir_ / "joint.log").string());
  group_.Start("control", Node(control), (dir_ / "control.log").string());
  auto status = WaitAll(std::chrono::seconds(60));
  EXPECT_NE(status["joint"], 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30)) << "no silent hang";
  const std::string text = Log("joint");
  EXPECT_NE(text.find("incompatible QoS"), std::string::npos) << text;
  EXPECT_NE(text.find("RELIABILITY"), std::string::npos) << text;
}

TEST_F(Nodes, BadQosInputGivesOneLineErrorAndNonZeroExit) {
  const std::string scenario = Scenario(1.0, Lane("pd", "pd.yaml"));
  const std::string malformed = (dir_ / "malformed.xml").string();
  std::ofstream(malformed) << "<dds><profiles><participant profile_name=\"x\">";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--profile", "no_such_profile"}, "unknown QoS profile 'no_such_profile_writer'"},
      {{"--qos", (dir_ / "missing.xml").string()}, "does not exist"},
      {{"--qos", malformed}, "was rejected by Fast DDS"},
  };
  int i = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    std::vector<std::string> args = {
        "joint", "--config", scenario, "--lane", "pd", "--domain", std::to_string(domain_)};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const std::string name = "bad" + std::to_string(i++);
    EXPECT_EQ(RunCommand(args, name, std::chrono::seconds(30)), 2);
    const std::string text = Log(name);
    std::size_t ours = 0;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("stiction: error: ", 0) == 0) {
        ++ours;
        EXPECT_NE(line.find(c.message), std::string::npos) << line;
      }
    }
    EXPECT_EQ(ours, 1u) << text;
  }
}

}  // namespace
}  // namespace stiction
