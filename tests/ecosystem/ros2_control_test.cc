// `stiction control --interface ros2` as a real process against a ros2_control
// robot that this test plays itself: a Fast DDS participant publishing
// sensor_msgs/JointState for two core::JointPlant joints stepped at 500 Hz
// with the Float64MultiArray efforts it receives. No ROS installation.
#include <gtest/gtest.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spdlog/sinks/null_sink.h>
#include <std_msgs/msg/Float64MultiArrayPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>

#include "../nodes/node_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"
#include "stiction/core/trajectory.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/writer.h"

namespace stiction::nodetest {
namespace {

constexpr double kRobotPeriodS = 0.002;  // 500 Hz broadcaster and hardware loop
constexpr double kDurationS = 4.0;

class Ros2Control : public NodeTest {
 protected:
  // Two lanes on the nominal joint with different trajectories, so that an
  // effort sent to the wrong joint shows as a tracking failure.
  std::string TwoLaneScenario() {
    std::ostringstream y;
    y << "name: ros2-test\nservo_period_s: 0.001\nduration_s: " << kDurationS
      << "\nsteady_state_from_s: 2.0\nseed: 3\njoint: " << kConfig
      << "/joints/nominal.yaml\n"
         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 2.0}\n"
         "lanes:\n"
         "  - name: a\n    compensator: "
      << kConfig
      << "/compensators/pd_robust.yaml\n"
         "  - name: b\n    trajectory: {amplitude_rad: 0.02, phase_rad: 1.5707963}\n"
         "    compensator: "
      << kConfig << "/compensators/pd_robust.yaml\n";
    const std::string path = (dir_ / "scenario.yaml").string();
    std::ofstream(path) << y.str();
    return path;
  }
};

struct Commands {
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<double> latest;
  std::uint64_t count{0};
  std::uint64_t wrong_size{0};
};

TEST_F(Ros2Control, DrivesTwoSimulatedJointsByNameInEitherOrderAndSkipsBadStates) {
  const std::string scenario_path = TwoLaneScenario();
  const core::ScenarioParams scenario = config::LoadScenarioFile(scenario_path);
  Start("control", {"control", "--interface", "ros2", "--config", scenario_path, "--lanes", "a,b",
                    "--ros-joint-names", "joint_a,joint_b", "--domain", std::to_string(domain_),
                    "--startup-timeout", "20", "--idle-exit", "5"});

  dds::LoadQosProfiles(kConfig + "/qos/ros2_control.xml");
  dds::LoadQosProfiles(kConfig + "/qos/ros2_mirror.xml");
  auto log =
      std::make_shared<spdlog::logger>("robot", std::make_shared<spdlog::sinks::null_sink_mt>());
  dds::Participant participant({domain_, "", ""}, log);
  // What a joint_state_broadcaster offers (ROS 2 default: reliable, keep last 10).
  dds::Writer<sensor_msgs::msg::dds_::JointState_PubSubType> states(participant, "rt/joint_states",
                                                                    {"ros2_mirror_writer", {}});
  Commands commands;
  dds::ReaderOptions ro;  // what a JointGroupEffortController requests: best effort
  ro.profile = "ros2_control_reader";
  ro.mode = dds::ReceiveMode::kCallback;
  ro.on_sample = [&commands](const void* sample, std::uint64_t) {
    const auto& m = *static_cast<const std_msgs::msg::dds_::Float64MultiArray_*>(sample);
    std::lock_guard<std::mutex> lock(commands.mutex);
    ++commands.count;
    if (m.data().size() != 2) {
      ++commands.wrong_size;
      return;
    }
    commands.latest = m.data();
    commands.arrived.notify_all();
  };
  dds::Reader<std_msgs::msg::dds_::Float64MultiArray_PubSubType> efforts(
      participant, "rt/effort_controller/commands", ro);
  ASSERT_TRUE(states.WaitForReaders(1, std::chrono::seconds(20))) << Log("control");
  ASSERT_TRUE(efforts.WaitForWriters(1, std::chrono::seconds(20))) << Log("control");

  std::vector<core::JointPlant> plants;
  std::vector<core::Trajectory> references;
  for (const core::LaneSpec& lane : scenario.lanes) {
    plants.emplace_back(lane.joint, scenario.load, std::vector<core::DriftEvent>{}, 3);
    references.emplace_back(lane.trajectory);
  }
  sensor_msgs::msg::dds_::JointState_ m;
  double peak_error_rad[2] = {0.0, 0.0};
  std::uint64_t unanswered = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t steps =
      static_cast<std::uint64_t>(std::llround((kDurationS + 0.2) / kRobotPeriodS));
  const std::uint64_t bad_lengths_at = 500, nan_at = 510;  // t = 1 s
  for (std::uint64_t k = 0; k < steps; ++k) {
    std::this_thread::sleep_until(start + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                              static_cast<double>(k) * kRobotPeriodS * 1e9)));
    const double t = static_cast<double>(k) * kRobotPeriodS;
    const double pa = plants[0].MeasurePosition();
    const double pb = plants[1].MeasurePosition();
    if (t >= scenario.SteadyStateFrom() && t <= kDurationS) {
      peak_error_rad[0] = std::max(peak_error_rad[0], std::abs(references[0].At(t).position_rad -
                                                               plants[0].state().position_rad));
      peak_error_rad[1] = std::max(peak_error_rad[1], std::abs(references[1].At(t).position_rad -
                                                               plants[1].state().position_rad));
    }
    const std::int64_t stamp_ns = static_cast<std::int64_t>(k) * 2000000LL;
    m.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / 1000000000LL));
    m.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1000000000LL));
    // The second half of the run: the broadcaster lists the joints reversed.
    if (t < 2.5) {
      m.name({"joint_a", "joint_b"});
      m.position({pa, pb});
    } else {
      m.name({"joint_b", "joint_a"});
      m.position({pb, pa});
    }
    m.velocity({});
    if (k == bad_lengths_at) m.position({pa});
    if (k == nan_at) m.position()[0] = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t before = 0;
    {
      std::lock_guard<std::mutex> lock(commands.mutex);
      before = commands.count;
    }
    states.Write(m);
    // The robot waits for the effort answering this state (bounded: 1 s) and
    // holds it over the next 2 ms: a synchronous robot, so the test compares
    // the controller's efforts with the in-process loop's, whatever this
    // host's timing (a shared VM wakes even SCHED_FIFO threads milliseconds
    // late). A robot that applies whatever came before its write adds a
    // whole period of delay (README "Drive a ros2_control robot"). The two
    // bad states get no answer: the robot holds the previous effort.
    double tau[2] = {0.0, 0.0};
    {
      std::unique_lock<std::mutex> lock(commands.mutex);
      // (Nor do the states after the scenario's duration: the run is over.)
      if (k != bad_lengths_at && k != nan_at && t < kDurationS &&
          !commands.arrived.wait_for(lock, std::chrono::seconds(1),
                                     [&] { return commands.count > before; })) {
        ++unanswered;
        std::printf("[ measured ] state %llu (t = %.3f s) unanswered\n",
                    static_cast<unsigned long long>(k), t);
      }
      if (commands.latest.size() == 2) {
        tau[0] = commands.latest[0];
        tau[1] = commands.latest[1];
      }
    }
    plants[0].Step(tau[0], kRobotPeriodS);
    plants[1].Step(tau[1], kRobotPeriodS);
  }
  ASSERT_EQ(WaitFor("control", std::chrono::seconds(15)), 0) << Log("control");
  // The controller's state reader is best effort (what a ros2_control robot's
  // peers request, config/qos/ros2_control.xml): a state lost on the wire is
  // never resent, and the robot holds the previous effort. Seen: 1, every
  // run: the effort answering state 0 (the controller's writer had not yet
  // matched the robot's reader when it wrote; volatile, so never resent).
  std::printf("[ measured ] %llu of %llu states unanswered within 1 s\n",
              static_cast<unsigned long long>(unanswered), static_cast<unsigned long long>(steps));
  EXPECT_LE(unanswered, 3u) << "states the controller did not answer within 1 s";
  const std::string out = Log("control");
  std::printf("peak error over the steady window: a %.4e rad, b %.4e rad\n", peak_error_rad[0],
              peak_error_rad[1]);
  {
    std::lock_guard<std::mutex> lock(commands.mutex);
    EXPECT_GT(commands.count, 1000u);
    EXPECT_EQ(commands.wrong_size, 0u);
  }
  EXPECT_NE(out.find("lengths 1, non-finite 1"), std::string::npos) << out;
  EXPECT_NE(out.find("name orders 2"), std::string::npos) << out;
  EXPECT_NE(out.find("array lengths differ"), std::string::npos) << out;
  EXPECT_NE(out.find("non-finite position: joint joint_a"), std::string::npos) << out;

  // The in-process run of the same lanes at the robot's rate, 500 Hz
  // (core::RunLane): what the same compensator does without a transport.
  core::ScenarioParams at_robot_rate = scenario;
  at_robot_rate.servo_period_s = kRobotPeriodS;
  at_robot_rate.Validate();
  for (std::size_t i = 0; i < 2; ++i) {
    const double inproc =
        core::RunLane(at_robot_rate, at_robot_rate.lanes[i]).metrics.peak_error_rad;
    std::printf(
        "[ measured ] lane %s: in-process 500 Hz peak error %.4e rad, ROS 2 loop at 500 Hz "
        "%.4e rad (%.2fx)\n",
        scenario.lanes[i].name.c_str(), inproc, peak_error_rad[i], peak_error_rad[i] / inproc);
    // Measured here: 1.00× on both lanes (the efforts are the in-process
    // loop's); the bound is 20 %.
    EXPECT_LT(peak_error_rad[i], 1.2 * inproc) << scenario.lanes[i].name;
  }
}

}  // namespace
}  // namespace stiction::nodetest
