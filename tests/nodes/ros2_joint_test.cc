// `stiction joint --interface ros2` as a real process: the simulated joints
// act as a ros2_control robot (sensor_msgs/JointState out, std_msgs/
// Float64MultiArray efforts in). Driven by `stiction control --interface
// ros2`, compared with the native real-time loop on the same scenario; and
// fed bad effort commands by a publisher this test plays itself.
#include <gtest/gtest.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spdlog/sinks/null_sink.h>
#include <std_msgs/msg/Float64MultiArrayPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "../support/realtime_host.h"
#include "node_test_support.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/writer.h"
#include "stiction/io/csv_table.h"

namespace stiction::nodetest {
namespace {

namespace fs = std::filesystem;

constexpr double kDurationS = 5.0;
constexpr double kSteadyFromS = 1.0;  // past the arming and the start transient

const std::string kPaper = kConfig + "/scenarios/paper.yaml";
const std::string kLanes = "pd,srwnn";  // paper.yaml's PD law alone and the default SRWNN

// max |θd − θm| of a joint's --record CSV over t − t0 >= kSteadyFromS, with
// paper.yaml's θd(t − t0) = 0.05 sin(2π(t − t0)/6) rad. t0: the joint's
// simulated time at which the controller's trajectory starts. The native
// controller's is the joint's (t0 = 0).
double PeakErrorFromRecord(const fs::path& csv, double t0) {
  const io::CsvTable table = io::ReadCsvTable(csv.string());
  const std::size_t t = table.Column("time_s");
  const std::size_t theta = table.Column("measured_position_rad");
  double peak = 0.0;
  for (const std::vector<double>& row : table.rows) {
    if (row[t] - t0 < kSteadyFromS) continue;
    const double desired = 0.05 * std::sin(2.0 * M_PI * (row[t] - t0) / 6.0);
    peak = std::max(peak, std::abs(desired - row[theta]));
  }
  return peak;
}

// The integer after `key` in a log, or nullopt.
std::optional<long long> LoggedNumber(const std::string& log, const std::string& key) {
  const std::size_t at = log.find(key);
  if (at == std::string::npos) return std::nullopt;
  return std::stoll(log.substr(at + key.size()));
}

class Ros2Joint : public NodeTest {
 protected:
  // As the other real-time node tests: SCHED_FIFO 50 as root, so that both
  // loops run above the rest of a shared machine, the same for each.
  void StartRealtime(const std::string& name, std::vector<std::string> args) {
    if (geteuid() == 0) args.insert(args.end(), {"--rt-priority", "50"});
    Start(name, args);
  }
};

TEST_F(Ros2Joint, DrivenByRos2ControlTracksWithinNativeRealtimeLoop) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string duration = std::to_string(kDurationS);
  const std::string domain = std::to_string(domain_);
  // The native real-time loop (stiction's own topics) ...
  const fs::path native_dir = dir_ / "native";
  StartRealtime(
      "joint-native",
      {"joint", "--config", kPaper, "--lanes", kLanes, "--mode", "realtime", "--duration", duration,
       "--record", native_dir.string(), "--stats", (dir_ / "native_stats.json").string(),
       "--domain", domain, "--topic-suffix", suffix_});
  StartRealtime("control-native", {"control", "--config", kPaper, "--lanes", kLanes, "--mode",
                                   "realtime", "--duration", duration, "--idle-exit", "3",
                                   "--domain", domain, "--topic-suffix", suffix_});
  auto status = WaitAll(std::chrono::seconds(40));
  ASSERT_EQ(status["joint-native"], 0) << Log("joint-native");
  ASSERT_EQ(status["control-native"], 0) << Log("control-native");

  // ... then the same scenario over the ROS 2 interface, on another domain.
  const std::string ros_domain = std::to_string(domain_ + 1);
  const fs::path ros_dir = dir_ / "ros2";
  const fs::path stats = dir_ / "ros2_stats.json";
  StartRealtime("joint-ros2", {"joint", "--interface", "ros2", "--config", kPaper, "--lanes",
                               kLanes, "--duration", duration, "--record", ros_dir.string(),
                               "--stats", stats.string(), "--domain", ros_domain});
  StartRealtime("control-ros2", {"control", "--interface", "ros2", "--config", kPaper, "--lanes",
                                 kLanes, "--ros-effort", "applied", "--duration", duration,
                                 "--idle-exit", "3", "--domain", ros_domain});
  status = WaitAll(std::chrono::seconds(40));
  ASSERT_EQ(status["joint-ros2"], 0) << Log("joint-ros2");
  ASSERT_EQ(status["control-ros2"], 0) << Log("control-ros2");

  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j.at("interface"), "ros2");
  EXPECT_TRUE(j.at("completed").get<bool>());
  EXPECT_EQ(j.at("cycles"), 5000);
  EXPECT_EQ(j.at("ros_commands").at("rejected"), 0);
  EXPECT_EQ(j.at("rejected_commands"), 0);
  EXPECT_GT(j.at("applied_commands").get<std::uint64_t>(), 2 * 2500u) << "the loop ran";
  EXPECT_NE(Log("control-ros2").find("peak error"), std::string::npos) << Log("control-ros2");

  // `stiction control --interface ros2` starts its trajectory at the first
  // state it accepts (header.stamp since then); states published while its
  // reader matched are lost on the best-effort reader. Both processes log
  // their side, so t0 is exact: an origin guessed one period off moves
  // srwnn's peak error by 5 % (θd moves 1.2e-5 rad in a period at its peak).
  const auto origin_stamp =
      LoggedNumber(Log("control-ros2"), "t = 0 of every lane's trajectory): header.stamp ");
  const auto epoch = LoggedNumber(Log("joint-ros2"), "header.stamp = simulated time + ");
  ASSERT_TRUE(origin_stamp && epoch) << Log("control-ros2") << Log("joint-ros2");
  const double origin_s = static_cast<double>(*origin_stamp - *epoch) * 1e-9;
  std::printf("[ measured ] the ROS 2 controller's time origin: joint t = %.4f s\n", origin_s);
  EXPECT_GE(origin_s, 0.0);
  EXPECT_LT(origin_s, 0.5);

  const nlohmann::json n = nlohmann::json::parse(std::ifstream(dir_ / "native_stats.json"));
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& native_lane = n.at("lanes").at(i);
    const nlohmann::json& ros_lane = j.at("lanes").at(i);
    const std::string lane = native_lane.at("lane");
    SCOPED_TRACE(lane);
    ASSERT_EQ(ros_lane.at("lane"), lane);
    const double native_peak = PeakErrorFromRecord(native_dir / (lane + ".joint_state.csv"), 0.0);
    const double ros_peak = PeakErrorFromRecord(ros_dir / (lane + ".joint_state.csv"), origin_s);
    std::printf(
        "[ measured ] paper.yaml %s, %.0f s real time: native loop peak error %.4e rad (late "
        "%llu, missing %llu of %llu, late wake-ups %llu), ROS 2 interface loop %.4e rad (%.2fx; "
        "missing %llu of %llu, applied before their state %llu, late wake-ups %llu)\n",
        lane.c_str(), kDurationS, native_peak,
        native_lane.at("late_commands").get<unsigned long long>(),
        native_lane.at("missing_commands").get<unsigned long long>(),
        native_lane.at("cycles").get<unsigned long long>(),
        n.at("late_cycles").get<unsigned long long>(), ros_peak, ros_peak / native_peak,
        ros_lane.at("missing_commands").get<unsigned long long>(),
        ros_lane.at("cycles").get<unsigned long long>(),
        j.at("ros_commands").at("before_state").get<unsigned long long>(),
        j.at("late_cycles").get<unsigned long long>());
    EXPECT_GT(native_peak, 0.0);
    // pd within 1.5x always. srwnn within 1.5x in every run in which neither
    // loop's joint entered its safe state: 0.98x-0.99x measured (README,
    // "Stand in for a ros2_control robot"; before the controller read
    // JointState.effort it learnt from the efforts a disarmed or safe joint
    // never applied, 0.90x-2.97x). After a safe state (20 ms of efforts not
    // delivered on this shared host, in 2 of 5 runs at load 11) the bumpless
    // re-entry tracks loosely for ~0.3 s by design, in either loop (13x-19x
    // measured), so that run's srwnn figure is printed, not held.
    const bool safe_state = native_lane.at("safe_state_entries").get<int>() > 0 ||
                            ros_lane.at("safe_state_entries").get<int>() > 0;
    if (lane == "pd" || !safe_state) {
      EXPECT_LT(ros_peak, 1.5 * native_peak);
    } else {
      std::printf("[ measured ] %s: a safe state in this run; the 1.5x bound is not held\n",
                  lane.c_str());
    }
  }
}

// A ROS 2 controller this test plays: it answers each JointState with the
// efforts of the current phase — good ones, then bad ones (wrong length, NaN,
// inf; and one command written with an old source timestamp), good again,
// then silence.
class Answerer {
 public:
  // Answers the next `count` states with `data` (count < 0: every state;
  // 0: none, silence).
  void Set(std::vector<double> data, int count) {
    std::lock_guard<std::mutex> lock(mutex_);
    data_ = std::move(data);
    left_ = count;
  }
  bool Done() {
    std::lock_guard<std::mutex> lock(mutex_);
    return left_ == 0;
  }
  // On the delivery thread, for each state.
  void OnState(const sensor_msgs::msg::dds_::JointState_& s,
               dds::Writer<std_msgs::msg::dds_::Float64MultiArray_PubSubType>& commands) {
    std::lock_guard<std::mutex> lock(mutex_);
    names_ = s.name();
    effort_ = s.effort();
    if (left_ == 0) return;
    message_.data(data_);
    commands.Write(message_);
    if (left_ > 0) --left_;
  }
  // The effort the joint applied last (JointState.effort) and the names.
  std::vector<double> effort() {
    std::lock_guard<std::mutex> lock(mutex_);
    return effort_;
  }
  std::vector<std::string> names() {
    std::lock_guard<std::mutex> lock(mutex_);
    return names_;
  }

 private:
  std::mutex mutex_;
  std::vector<double> data_;
  int left_{0};
  std_msgs::msg::dds_::Float64MultiArray_ message_;
  std::vector<double> effort_;
  std::vector<std::string> names_;
};

TEST_F(Ros2Joint, RejectsBadCommandsCountsThemAndGoesSafeWhenTheyStop) {
  STICTION_REQUIRE_REALTIME_HOST();
  const fs::path stats = dir_ / "stats.json";
  Start("joint",
        {"joint", "--interface", "ros2", "--config", kPaper, "--lanes", "pd,srwnn",
         "--ros-joint-names", "shoulder,elbow", "--duration", "4", "--stats", stats.string(),
         "--command-timeout-ms", "20", "--domain", std::to_string(domain_)});

  dds::LoadQosProfiles(kConfig + "/qos/ros2_control.xml");
  auto log =
      std::make_shared<spdlog::logger>("ros", std::make_shared<spdlog::sinks::null_sink_mt>());
  dds::Participant participant({domain_, "", ""}, log);
  dds::Writer<std_msgs::msg::dds_::Float64MultiArray_PubSubType> commands(
      participant, "rt/effort_controller/commands", {"ros2_control_writer", {}});
  Answerer answerer;
  dds::ReaderOptions ro;
  ro.profile = "ros2_control_reader";
  ro.mode = dds::ReceiveMode::kCallback;
  ro.on_sample = [&](const void* sample, std::uint64_t) {
    answerer.OnState(*static_cast<const sensor_msgs::msg::dds_::JointState_*>(sample), commands);
  };
  dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType> states(participant, "rt/joint_states",
                                                                    ro);
  ASSERT_TRUE(commands.WaitForReaders(1, std::chrono::seconds(20))) << Log("joint");
  ASSERT_TRUE(states.WaitForWriters(1, std::chrono::seconds(20))) << Log("joint");

  const auto wait_until = [](const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < deadline) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };
  const auto applies = [&](double a, double b) {
    return wait_until([&] { return answerer.effort() == std::vector<double>{a, b}; });
  };
  // Below the static friction (1.2 N·m): the joints stay put.
  answerer.Set({0.2, -0.1}, -1);
  EXPECT_TRUE(applies(0.2, -0.1)) << "good commands arm the joint\n" << Log("joint");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(answerer.names(), (std::vector<std::string>{"shoulder", "elbow"}));
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> bad = {
      {0.3}, {0.3, 0.3, 0.3}, {std::numeric_limits<double>::quiet_NaN(), 0.3}, {0.2, inf}};
  for (const std::vector<double>& data : bad) {
    answerer.Set(data, 40);
    EXPECT_TRUE(wait_until([&] { return answerer.Done(); }));
  }
  {
    std_msgs::msg::dds_::Float64MultiArray_ m;  // written 1 s ago: older than the timeout
    m.data({0.5, 0.5});
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const double old_s = std::chrono::duration<double>(now).count() - 1.0;
    commands.entity().write_w_timestamp(&m, eprosima::fastdds::dds::HANDLE_NIL,
                                        eprosima::fastrtps::Time_t(old_s));
  }
  EXPECT_TRUE(applies(0.0, 0.0)) << "no valid command: safe state\n" << Log("joint");
  answerer.Set({0.2, -0.1}, -1);
  EXPECT_TRUE(applies(0.2, -0.1)) << "good commands re-arm the joint\n" << Log("joint");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  answerer.Set({}, 0);  // silence: the joint must go to its safe state on its own
  EXPECT_TRUE(applies(0.0, 0.0)) << "no command: safe state\n" << Log("joint");

  ASSERT_EQ(WaitFor("joint", std::chrono::seconds(20)), 0) << Log("joint");
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  const nlohmann::json& r = j.at("ros_commands");
  SCOPED_TRACE(j.dump(2));
  // Best effort on one host: (nearly) every message arrives; each kind counted.
  EXPECT_GT(r.at("wrong_size").get<int>(), 40);
  EXPECT_LE(r.at("wrong_size").get<int>(), 80);
  EXPECT_GT(r.at("not_finite").get<int>(), 40);
  EXPECT_LE(r.at("not_finite").get<int>(), 80);
  EXPECT_EQ(r.at("too_old"), 1);
  EXPECT_GT(r.at("accepted").get<int>(), 400);
  EXPECT_EQ(
      r.at("rejected").get<int>(),
      r.at("wrong_size").get<int>() + r.at("not_finite").get<int>() + r.at("too_old").get<int>());
  // Each lane's gate rejected what it took of them, and went safe at the end.
  for (const nlohmann::json& lane : j.at("lanes")) {
    EXPECT_GT(lane.at("rejected_commands").get<int>(), 0) << lane.at("lane");
    EXPECT_GE(lane.at("safe_state_entries").get<int>(), 2) << lane.at("lane");
  }
  // Logged once per kind, not per message.
  const std::string text = Log("joint");
  for (const char* kind : {"rejected (wrong size:", "rejected (not finite:",
                           "rejected (older than the command timeout:"}) {
    std::size_t count = 0;
    for (std::size_t at = text.find(kind); at != std::string::npos; at = text.find(kind, at + 1)) {
      ++count;
    }
    EXPECT_EQ(count, 1u) << kind;
  }
  EXPECT_NE(text.find("SAFE STATE"), std::string::npos);
}

TEST_F(Ros2Joint, RefusesLockstepWithOneLineError) {
  const int status = RunCommand({"joint", "--interface", "ros2", "--mode", "lockstep", "--config",
                                 kPaper, "--lane", "pd", "--domain", std::to_string(domain_)},
                                "joint", std::chrono::seconds(20));
  EXPECT_EQ(status, 2) << "bad configuration";
  EXPECT_NE(Log("joint").find("--interface ros2 runs in real time only"), std::string::npos)
      << Log("joint");
}

}  // namespace
}  // namespace stiction::nodetest
