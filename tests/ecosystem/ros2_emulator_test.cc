// `stiction control --interface ros2` driving a ROS 2 robot that stiction did
// not write: cyclone_ros2_robot (plain Cyclone DDS C, its own LuGre plant at
// 500 Hz, tests/ecosystem/cyclone_ros2_robot.c) and the controller as real
// processes over UDP on the loopback interface. The robot's own record of
// its joints is held against the in-process run (core::RunLane) of the same
// lanes on the stiction joint file with the robot's parameters
// (data/cyclone_ros2_robot_joint.yaml) at the robot's 2 ms period.
#include <gtest/gtest.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <std_msgs/msg/Float64MultiArrayPubSubTypes.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "../nodes/node_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"
#include "stiction/core/trajectory.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/writer.h"
#include "stiction/io/csv_table.h"

namespace stiction::nodetest {
namespace {

const std::string kRobot = CYCLONE_ROS2_ROBOT;
const std::string kData = ECOSYSTEM_TEST_DATA_DIR;

// Those of data/ros2_emulator_scenario.yaml (checked in each test).
constexpr double kDurationS = 12.0;      // two periods of θd
constexpr double kSteadyFromS = 6.0;     // the second one
constexpr double kRobotPeriodS = 0.002;  // 500 Hz

// What the robot's CSV says about one joint.
struct JointRecord {
  double peak_error_rad{0.0};  // over t ∈ [kSteadyFromS, kDurationS) of the controller's clock
  double peak_effort_nm{0.0};  // over the whole run
};

class Ros2Emulator : public NodeTest {
 protected:
  void SetUp() override {
    NodeTest::SetUp();
    // The pd lane drives joint_a, the srwnn lane joint_b: one plant, but
    // errors 14× apart, so efforts sent to the wrong joint show.
    scenario_path_ = kData + "/ros2_emulator_scenario.yaml";
    // Both vendors on lo only, unicast discovery to 127.0.0.1 (as
    // CycloneInterop): Cyclone through CYCLONEDDS_URI, Fast DDS through
    // udp_only.xml restricted to 127.0.0.1.
    std::ofstream(dir_ / "cyclone.xml")
        << "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
           "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
           "<ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><SPDPInterval>1s</SPDPInterval>"
           "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>\n";
    std::ifstream in(kConfig + "/qos/udp_only.xml");
    std::string xml((std::istreambuf_iterator<char>(in)), {});
    Replace(xml, "<type>UDPv4</type>",
            "<type>UDPv4</type><interfaceWhiteList><address>127.0.0.1</address>"
            "</interfaceWhiteList>");
    Replace(xml, "<useBuiltinTransports>false</useBuiltinTransports>",
            "<useBuiltinTransports>false</useBuiltinTransports><builtin><initialPeersList>"
            "<locator><udpv4><address>127.0.0.1</address></udpv4></locator>"
            "</initialPeersList></builtin>");
    Replace(xml, "profile_name=\"udp_only_", "profile_name=\"udp_loopback_");
    std::ofstream(dir_ / "udp_loopback.xml") << xml;
  }

  static void Replace(std::string& text, const std::string& from, const std::string& to) {
    std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << "udp_only.xml has no '" << from << "'";
    for (; at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  }

  // Starts the robot (`robot_args` added), and with `with_controller` the
  // controller on lanes pd → joint_a, srwnn → joint_b; waits (bounded) for
  // both and returns the robot's CSV. Processes and their files are named
  // robot<tag> and control<tag>.
  io::CsvTable Run(const std::string& tag, const std::vector<std::string>& robot_args,
                   bool with_controller, double robot_duration_s) {
    robot_ = "robot" + tag;
    control_ = "control" + tag;
    const std::string csv = (dir_ / (robot_ + ".csv")).string();
    std::vector<std::string> robot = {
        "/usr/bin/env", "CYCLONEDDS_URI=file://" + (dir_ / "cyclone.xml").string(), kRobot,
        "--domain", std::to_string(domain_), "--joints", "joint_a,joint_b", "--duration",
        std::to_string(robot_duration_s), "--csv", csv,
        // A synchronous robot: each cycle waits (up to 500 ms) for the effort
        // answering its state, so the loop does not depend on how this
        // shared host schedules the three processes. (It waits only while
        // a controller answers: without one it runs at 500 Hz.)
        "--answer-wait-ms", "500", "--command-timeout-ms", "1000",
        // This test's own topics, in case another test shares the domain.
        "--joint-states-topic", StatesTopic(), "--command-topic", CommandTopic()};
    if (with_controller) robot.insert(robot.end(), {"--wait-controller", "30"});
    robot.insert(robot.end(), robot_args.begin(), robot_args.end());
    group_.Start(robot_, robot, (dir_ / (robot_ + ".log")).string());
    if (with_controller) {
      std::vector<std::string> control = {"control",      "--interface", "ros2",    "--config",
                                          scenario_path_, "--lanes",     "pd,srwnn"};
      control.insert(control.end(),
                     {"--ros-joint-names", "joint_a,joint_b", "--ros-joint-states-topic",
                      StatesTopic(), "--ros-command-topic", CommandTopic()});
      control.insert(control.end(),
                     {"--domain", std::to_string(domain_), "--qos",
                      (dir_ / "udp_loopback.xml").string(), "--profile", "udp_loopback"});
      // Bounds well past the synchronous robot's waits.
      control.insert(control.end(), {"--startup-timeout", "30", "--idle-exit", "5",
                                     "--command-timeout-ms", "2000"});
      Start(control_, control);
    }
    const std::map<std::string, int> status = WaitAll(std::chrono::seconds(90));
    EXPECT_EQ(status.count(robot_) ? status.at(robot_) : -1, 0) << Log(robot_);
    if (with_controller) {
      EXPECT_EQ(status.count(control_) ? status.at(control_) : -1, 0) << Log(control_);
      std::printf("[ measured ] %s", Log(control_).c_str());
    }
    std::printf("[ measured ] %s", Log(robot_).c_str());
    return io::ReadCsvTable(csv);
  }

  // Peak |θd − θ| per joint from the robot's record. The controller's clock
  // starts at the first state it accepts, whose answer is the first command
  // the robot applies (the first row with a command age): that row is t = 0
  // of θd.
  std::map<std::string, JointRecord> Evaluate(const io::CsvTable& t,
                                              const core::ScenarioParams& scenario) {
    const std::size_t time = t.Column("time_s");
    const std::size_t age = t.Column("joint_a_command_age_s");
    double origin_s = 0.0;
    for (const auto& row : t.rows) {
      if (std::isfinite(row[age])) {
        origin_s = row[time];
        break;
      }
    }
    std::printf("[ measured ] the controller's time origin: robot t = %.3f s\n", origin_s);
    const core::Trajectory reference(scenario.trajectory);
    std::map<std::string, JointRecord> out;
    for (const std::string joint : {"joint_a", "joint_b"}) {
      const std::size_t position = t.Column(joint + "_position_rad");
      const std::size_t effort = t.Column(joint + "_effort_nm");
      JointRecord& r = out[joint];
      for (const auto& row : t.rows) {
        r.peak_effort_nm = std::max(r.peak_effort_nm, std::abs(row[effort]));
        const double s = row[time] - origin_s;
        if (s < kSteadyFromS - 1e-9 || s > kDurationS - kRobotPeriodS / 2) continue;
        r.peak_error_rad =
            std::max(r.peak_error_rad, std::abs(reference.At(s).position_rad - row[position]));
      }
    }
    return out;
  }

  // The in-process peak errors of the lanes (stiction's plant, same period).
  std::map<std::string, double> InProcess(const core::ScenarioParams& scenario) {
    EXPECT_EQ(scenario.duration_s, kDurationS);
    EXPECT_EQ(scenario.SteadyStateFrom(), kSteadyFromS);
    EXPECT_EQ(scenario.servo_period_s, kRobotPeriodS);
    std::map<std::string, double> peak;
    for (const core::LaneSpec& lane : scenario.lanes) {
      peak[lane.name] = core::RunLane(scenario, lane).metrics.peak_error_rad;
    }
    return peak;
  }

  std::string StatesTopic() const { return "rt/joint_states" + suffix_; }
  std::string CommandTopic() const { return "rt/effort_controller/commands" + suffix_; }

  std::string scenario_path_;
  std::string robot_, control_;  // of the last Run
};

// The comparisons below hold the robot against stiction's plant on
// data/cyclone_ros2_robot_joint.yaml: that only means something while both
// simulate the same joint. The robot prints the constants it simulates
// (`--print-plant`, from its kPlant), and each lane's joint of the scenario,
// as stiction's joint config reader loaded it, must match them exactly.
TEST_F(Ros2Emulator, RobotSimulatesTheJointOfItsStictionFile) {
  std::map<std::string, std::string> robot;
  {
    FILE* out = popen((kRobot + " --print-plant").c_str(), "r");
    ASSERT_NE(out, nullptr) << kRobot;
    char line[256];
    while (std::fgets(line, sizeof line, out) != nullptr) {
      std::istringstream fields(line);
      std::string key, value;
      ASSERT_TRUE(fields >> key >> value) << "not `key value`: " << line;
      EXPECT_TRUE(robot.emplace(key, value).second) << "printed twice: " << key;
    }
    ASSERT_EQ(pclose(out), 0) << kRobot << " --print-plant";
  }
  const auto number = [&](const std::string& key) {
    const auto it = robot.find(key);
    if (it == robot.end()) {
      ADD_FAILURE() << "the robot does not print " << key;
      return std::numeric_limits<double>::quiet_NaN();
    }
    return std::strtod(it->second.c_str(), nullptr);  // %.17g: the double itself
  };
  const core::ScenarioParams scenario = config::LoadScenarioFile(scenario_path_);
  EXPECT_EQ(scenario.servo_period_s, number("servo_period_s"));
  ASSERT_FALSE(scenario.lanes.empty());
  for (const core::LaneSpec& lane : scenario.lanes) {
    SCOPED_TRACE("lane " + lane.name + " of " + scenario_path_);
    const core::JointParams& j = lane.joint;
    EXPECT_EQ(j.inertia_kg_m2, number("inertia_kg_m2"));
    EXPECT_EQ(j.viscous_nm_s_rad, number("viscous_nm_s_rad"));
    EXPECT_EQ(j.stiffness_nm_rad, number("stiffness_nm_rad"));
    EXPECT_EQ(j.gravity_nm, number("gravity_nm"));
    EXPECT_EQ(j.torque_limit_nm, number("torque_limit_nm"));
    EXPECT_EQ(std::string(core::FrictionModelName(j.friction.model)), robot["friction.model"]);
    EXPECT_EQ(j.friction.sigma0_nm_rad, number("friction.sigma0_nm_rad"));
    EXPECT_EQ(j.friction.sigma1_nm_s_rad, number("friction.sigma1_nm_s_rad"));
    EXPECT_EQ(j.friction.sigma2_nm_s_rad, number("friction.sigma2_nm_s_rad"));
    EXPECT_EQ(j.friction.coulomb_nm, number("friction.coulomb_nm"));
    EXPECT_EQ(j.friction.static_nm, number("friction.static_nm"));
    EXPECT_EQ(j.friction.stribeck_velocity_rad_s, number("friction.stribeck_velocity_rad_s"));
    EXPECT_TRUE(j.unmodelled_friction.empty()) << "the robot's friction is plain LuGre";
    EXPECT_EQ(static_cast<double>(j.encoder.counts_per_rev), number("encoder.counts_per_rev"));
    EXPECT_EQ(j.encoder.noise_std_rad, number("encoder.noise_std_rad"));
  }
  EXPECT_EQ(robot.size(), 15u) << "a constant the test does not compare";
}

TEST_F(Ros2Emulator, PdAndSrwnnTrackWithinTwentyPercentOfInProcessInEitherNameOrder) {
  const core::ScenarioParams scenario = config::LoadScenarioFile(scenario_path_);
  const std::map<std::string, double> inproc = InProcess(scenario);
  const std::map<std::string, std::string> joint_of = {{"pd", "joint_a"}, {"srwnn", "joint_b"}};
  std::map<std::string, JointRecord> by_order[2];
  for (int reversed = 0; reversed < 2; ++reversed) {
    std::vector<std::string> args;
    if (reversed) args.push_back("--reverse");
    const io::CsvTable csv = Run(reversed ? "_reversed" : "", args, true, kDurationS + 0.1);
    if (HasFailure()) return;
    by_order[reversed] = Evaluate(csv, scenario);
    const std::string control = Log(control_);
    EXPECT_NE(control.find("scenario finished"), std::string::npos) << control;
    EXPECT_NE(Log(robot_).find("rejected 0 "), std::string::npos) << Log(robot_);
    for (const auto& [lane, joint] : joint_of) {
      const double peak = by_order[reversed][joint].peak_error_rad;
      std::printf(
          "[ measured ] %s names: lane %s on %s: robot's peak error %.4e rad, in-process at 2 ms "
          "%.4e rad (%.3fx)\n",
          reversed ? "reversed" : "robot-order", lane.c_str(), joint.c_str(), peak, inproc.at(lane),
          peak / inproc.at(lane));
      EXPECT_LT(std::abs(peak / inproc.at(lane) - 1.0), 0.2) << lane << " on " << joint;
    }
    // The pd lane's joint and the srwnn lane's are told apart (14× in process).
    EXPECT_GT(by_order[reversed]["joint_a"].peak_error_rad,
              5.0 * by_order[reversed]["joint_b"].peak_error_rad);
  }
  for (const std::string joint : {"joint_a", "joint_b"}) {
    const double a = by_order[0][joint].peak_error_rad, b = by_order[1][joint].peak_error_rad;
    EXPECT_LT(std::abs(b / a - 1.0), 0.02) << joint << ": robot order " << a << ", reversed " << b;
  }
}

TEST_F(Ros2Emulator, WithoutAControllerTheJointsStayAtRestAndDoNotTrack) {
  const core::ScenarioParams scenario = config::LoadScenarioFile(scenario_path_);
  const double pd_inproc = InProcess(scenario).at("pd");
  // No controller on the domain: the robot starts at once and runs θd's
  // whole steady window; the efforts stay zero and nothing moves.
  const io::CsvTable csv = Run("", {}, false, kDurationS);
  if (HasFailure()) return;
  const std::map<std::string, JointRecord> record = Evaluate(csv, scenario);
  for (const auto& [joint, r] : record) {
    std::printf("[ measured ] no controller: %s peak error %.4e rad, peak effort %.3g N·m\n",
                joint.c_str(), r.peak_error_rad, r.peak_effort_nm);
    EXPECT_EQ(r.peak_effort_nm, 0.0) << joint;
    EXPECT_GT(r.peak_error_rad, 0.9 * 0.05) << joint;  // θd's amplitude: not tracked at all
    EXPECT_GT(r.peak_error_rad, 5.0 * pd_inproc) << joint;
  }
  EXPECT_NE(Log(robot_).find("commands received 0,"), std::string::npos) << Log(robot_);
}

// The robot's own command handling, fed by a test publisher (Fast DDS): a
// valid command is applied, one of the wrong length and one with a NaN are
// rejected and counted (the held effort stays), and once the newest valid
// command is older than the timeout the effort is zero.
TEST_F(Ros2Emulator, RejectsBadCommandsHoldsTheLastValidOneThenZeroEffort) {
  const std::string csv = (dir_ / "robot.csv").string();
  group_.Start("robot",
               {"/usr/bin/env",
                "CYCLONEDDS_URI=file://" + (dir_ / "cyclone.xml").string(),
                kRobot,
                "--domain",
                std::to_string(domain_),
                "--joints",
                "joint_a,joint_b",
                "--duration",
                "3",
                "--csv",
                csv,
                "--command-timeout-ms",
                "100",
                "--wait-controller",
                "30",
                "--settle-ms",
                "200",
                "--joint-states-topic",
                StatesTopic(),
                "--command-topic",
                CommandTopic()},
               (dir_ / "robot.log").string());
  dds::LoadQosProfiles((dir_ / "udp_loopback.xml").string());
  dds::LoadQosProfiles(kConfig + "/qos/ros2_control.xml");
  auto log =
      std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
  dds::Participant participant({domain_, "udp_loopback_participant", ""}, log);
  dds::Writer<std_msgs::msg::dds_::Float64MultiArray_PubSubType> commands(
      participant, CommandTopic(), {"ros2_control_writer", {}});
  dds::ReaderOptions ro;
  ro.profile = "ros2_control_reader";
  dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType> states(participant, StatesTopic(), ro);
  ASSERT_TRUE(commands.WaitForReaders(1, std::chrono::seconds(30))) << Log("robot");
  ASSERT_TRUE(WaitForLog("robot", "# matched", std::chrono::seconds(30))) << Log("robot");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // past --settle-ms: running
  std_msgs::msg::dds_::Float64MultiArray_ m;
  m.data({0.5, -0.25});
  commands.Write(m);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  m.data({0.7});  // one value for two joints
  commands.Write(m);
  m.data({std::numeric_limits<double>::quiet_NaN(), 0.1});
  commands.Write(m);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  m.data({0.3, 0.2});
  commands.Write(m);  // then silence: held for 100 ms, then zero effort
  ASSERT_EQ(WaitFor("robot", std::chrono::seconds(30)), 0) << Log("robot");
  const std::string out = Log("robot");
  std::printf("[ measured ] %s", out.c_str());
  EXPECT_NE(out.find("commands received 4, accepted 2, rejected 2 (wrong length 1, non-finite 1)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("timeouts 1 "), std::string::npos) << out;
  const io::CsvTable t = io::ReadCsvTable(csv);
  const std::size_t a = t.Column("joint_a_effort_nm"), b = t.Column("joint_b_effort_nm");
  std::map<std::pair<double, double>, int> rows_with;
  for (const auto& row : t.rows) ++rows_with[{row[a], row[b]}];
  std::set<std::pair<double, double>> seen;
  for (const auto& [efforts, n] : rows_with) seen.insert(efforts);
  // Only ever nothing, the first or the last valid command; never the
  // rejected ones' values.
  EXPECT_EQ(seen, (std::set<std::pair<double, double>>{{0.0, 0.0}, {0.5, -0.25}, {0.3, 0.2}}));
  // The last one is held while it is at most 100 ms old (wall clock: how
  // many cycles that is depends on how this host schedules the robot), then
  // the effort is zero to the end.
  const std::size_t age = t.Column("joint_a_command_age_s");
  int held = 0, zero_after = 0;
  for (const auto& row : t.rows) {
    if (row[a] == 0.3 && row[b] == 0.2) {
      ++held;
      EXPECT_LE(row[age], 0.1);
    } else if (held > 0) {
      ++zero_after;
      EXPECT_EQ(row[a], 0.0);
      EXPECT_GT(row[age], 0.1);
    }
  }
  std::printf("[ measured ] the last valid command was applied in %d cycles, then zero in %d\n",
              held, zero_after);
  EXPECT_GT(held, 1);
  EXPECT_GT(zero_after, 100);
}

}  // namespace
}  // namespace stiction::nodetest
