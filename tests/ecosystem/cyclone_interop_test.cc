// A second DDS vendor sees the joint: an Eclipse Cyclone DDS reader
// (cyclone_joint_states_reader.c, types from idl/ros2/ through idlc) reads
// the ROS 2 mirror of a real `stiction joint` (Fast DDS, UDP only) over UDP on
// the loopback interface, and every decoded sample is checked against the
// joint's own record of the states it published.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "../support/realtime_host.h"
#include "stiction/cli/process_group.h"
#include "stiction/dds/test_ids.h"
#include "stiction/io/csv_table.h"
#include "stiction/joint/ros_joint_states.h"

namespace stiction {
namespace {

namespace fs = std::filesystem;
using cli::ProcessGroup;

const std::string kBinary = STICTION_BINARY;
const std::string kConfig = STICTION_CONFIG_DIR;
const std::string kReader = CYCLONE_READER;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> parts;
  std::stringstream s(line);
  for (std::string part; std::getline(s, part, sep);) parts.push_back(part);
  if (!line.empty() && line.back() == sep) parts.emplace_back();
  return parts;
}

class CycloneInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("stiction_ecosystem_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    domain_ = dds::PidBasedDomainId(21);
    suffix_ = dds::PidTopicSuffix();
  }
  void TearDown() override { group_.StopAll(); }

  // Waits (bounded) until `name`'s log contains `text` or it exited.
  bool WaitForLog(const std::string& name, const std::string& text, std::chrono::seconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < deadline) {
      if (ReadAll(dir_ / (name + ".log")).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Waits (bounded) for every started process to exit; returns name → status.
  std::map<std::string, int> WaitAll(std::chrono::seconds bound) {
    std::map<std::string, int> status = group_.WaitAll(bound);
    EXPECT_EQ(group_.running(), 0u) << "processes still running after the bound";
    return status;
  }

  // What one run produced: the reader's output and the joint's own record.
  struct Run {
    std::string reader_log;
    io::CsvTable record;                          // of the first lane
    std::map<std::string, io::CsvTable> records;  // every lane's
    std::int64_t wall_start_ns{0};                // system clock before the joint started
    std::int64_t wall_end_ns{0};                  // and after every process ended
  };

  // Starts the Cyclone reader, then a 3 s `stiction joint` (lane pd, noisy
  // encoder, --record) in `mode` with `joint_args`, and once Cyclone has
  // matched the mirror writer the controller; waits (bounded) for all.
  Run RunJointWithCycloneReader(const std::string& mode, std::uint64_t expected,
                                const std::vector<std::string>& joint_args,
                                const std::vector<std::string>& lanes = {"pd"}) {
    Run run;
    std::string lane_list;
    for (const std::string& lane : lanes) lane_list += (lane_list.empty() ? "" : ",") + lane;
    const std::string compensator = mode == "lockstep" ? "pd.yaml" : "pd_robust.yaml";
    // 3 s at 1 kHz with a noisy encoder, so the measured position (what the
    // mirror publishes) differs from the true one.
    const fs::path scenario = dir_ / "scenario.yaml";
    std::ofstream(scenario) << "name: cyclone-interop\nservo_period_s: 0.001\nduration_s: 3.0\n"
                               "steady_state_from_s: 0.5\nseed: 5\njoint: "
                            << kConfig
                            << "/joints/nominal.yaml\n"
                               "encoder: {counts_per_rev: 1048576, noise_std_rad: 1.0e-5}\n"
                               "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\n"
                               "lanes:\n";
    // Lanes after the first run other compensators: their joints move
    // differently, so a mirror that mixed lanes up would not match the records.
    const std::vector<std::string> others = {"srwnn_paper.yaml", "srwnn_tuned.yaml"};
    for (std::size_t i = 0; i < lanes.size(); ++i) {
      std::ofstream(scenario, std::ios::app)
          << "  - name: " << lanes[i] << "\n    compensator: " << kConfig << "/compensators/"
          << (i == 0 ? compensator : others[(i - 1) % others.size()]) << "\n";
    }
    // Both vendors on the loopback interface only, with unicast discovery to
    // 127.0.0.1 (lo has no multicast): Cyclone through CYCLONEDDS_URI, Fast DDS
    // through udp_only.xml (the shipped UDP-only QoS, no SHM) with its UDP
    // transport restricted to 127.0.0.1 and 127.0.0.1 as initial peer.
    const fs::path cyclone_xml = dir_ / "cyclone.xml";
    std::ofstream(cyclone_xml)
        << "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
           "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
           "<ParticipantIndex>auto</ParticipantIndex><SPDPInterval>1s</SPDPInterval>"
           "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>\n";
    const fs::path fastdds_xml = dir_ / "udp_loopback.xml";
    {
      std::string xml = ReadAll(kConfig + "/qos/udp_only.xml");
      const auto replace = [&xml](const std::string& from, const std::string& to) {
        std::size_t at = xml.find(from);
        ASSERT_NE(at, std::string::npos) << "udp_only.xml has no '" << from << "'";
        for (; at != std::string::npos; at = xml.find(from, at + to.size())) {
          xml.replace(at, from.size(), to);
        }
      };
      replace("<type>UDPv4</type>",
              "<type>UDPv4</type><interfaceWhiteList><address>127.0.0.1</address>"
              "</interfaceWhiteList>");
      replace("<useBuiltinTransports>false</useBuiltinTransports>",
              "<useBuiltinTransports>false</useBuiltinTransports><builtin><initialPeersList>"
              "<locator><udpv4><address>127.0.0.1</address></udpv4></locator>"
              "</initialPeersList></builtin>");
      replace("profile_name=\"udp_only_", "profile_name=\"udp_loopback_");
      std::ofstream(fastdds_xml) << xml;
    }
    fs::create_directories(dir_ / "record");
    const std::string topic = "rt/joint_states" + suffix_;
    const std::string domain = std::to_string(domain_);
    const std::string qos = fastdds_xml.string();
    std::vector<std::string> joint = {
        kBinary, "joint", "--config", scenario.string(), "--lanes", lane_list, "--mode", mode,
        "--domain", domain, "--topic-suffix", suffix_, "--qos", qos, "--profile", "udp_loopback",
        "--record", (dir_ / "record").string(), "--ros-readers", "1",
        // the mirror is not suffixed: this test's own topic
        "--ros-topic", topic};
    joint.insert(joint.end(), joint_args.begin(), joint_args.end());

    run.wall_start_ns = SystemNs();
    // reader.log gets both of its streams: "#" lines on stderr, samples on stdout.
    group_.Start("reader",
                 {"/usr/bin/env", "CYCLONEDDS_URI=file://" + cyclone_xml.string(), kReader, domain,
                  topic, std::to_string(expected), "60"},
                 (dir_ / "reader.log").string());
    group_.Start("joint", joint, (dir_ / "joint.log").string());
    // --ros-readers 1: the run starts only when the mirror writer has matched
    // the Cyclone reader (and the controller), so no mirrored state goes out
    // before.
    group_.Start("control",
                 {kBinary, "control", "--config", scenario.string(), "--lanes", lane_list, "--mode",
                  mode, "--domain", domain, "--topic-suffix", suffix_, "--qos", qos, "--profile",
                  "udp_loopback", "--idle-exit", "5"},
                 (dir_ / "control.log").string());
    std::map<std::string, int> status = WaitAll(std::chrono::seconds(90));
    run.wall_end_ns = SystemNs();
    run.reader_log = ReadAll(dir_ / "reader.log");
    EXPECT_EQ(status["joint"], 0) << ReadAll(dir_ / "joint.log");
    // 0: all `expected` samples; 1: fewer (the callers bound the loss).
    EXPECT_TRUE(status["reader"] == 0 || status["reader"] == 1) << run.reader_log;
    for (const std::string& lane : lanes) {
      run.records[lane] =
          io::ReadCsvTable((dir_ / "record" / (lane + ".joint_state.csv")).string());
    }
    run.record = run.records[lanes.front()];
    return run;
  }

  static std::int64_t SystemNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

  // Checks every decoded sample against the record: the state whose
  // simulated time is (stamp − epoch_ns) has exactly the decoded measured
  // position, velocity and applied torque, and a sequence that is a multiple
  // of `decimation`. Returns the number of samples checked.
  static std::uint64_t CheckSamples(const Run& run, std::int64_t epoch_ns, std::uint64_t decimation,
                                    const std::string& frame_id, const std::string& name,
                                    const io::CsvTable* lane_record = nullptr,
                                    bool only_this_name = false) {
    const io::CsvTable& record = lane_record != nullptr ? *lane_record : run.record;
    const std::size_t time_col = record.Column("time_s");
    const std::size_t seq_col = record.Column("sequence");
    const std::size_t measured_col = record.Column("measured_position_rad");
    const std::size_t true_col = record.Column("true_position_rad");
    const std::size_t velocity_col = record.Column("true_velocity_rad_s");
    const std::size_t effort_col = record.Column("applied_torque_nm");
    std::map<std::int64_t, const std::vector<double>*> by_stamp;
    for (const std::vector<double>& row : record.rows) {
      by_stamp[joint::SimTimeNs(row[time_col])] = &row;
    }

    std::uint64_t decoded = 0;
    std::uint64_t measured_differs = 0;
    std::int64_t previous_ns = -1;
    for (const std::string& line : Split(run.reader_log, '\n')) {
      if (line.empty() || line[0] == '#') continue;
      SCOPED_TRACE(line);
      const std::vector<std::string> f = Split(line, ',');
      if (f.size() != 7u) {
        ADD_FAILURE() << "not 7 fields";
        continue;
      }
      if (only_this_name && f[3] != name) continue;
      const std::int64_t stamp_ns = std::stoll(f[0]) * 1000000000LL + std::stoll(f[1]);
      EXPECT_GT(stamp_ns, previous_ns) << "stamps must increase";
      previous_ns = stamp_ns;
      EXPECT_EQ(f[2], frame_id);
      EXPECT_EQ(f[3], name);
      const auto it = by_stamp.find(stamp_ns - epoch_ns);
      if (it == by_stamp.end()) {
        ADD_FAILURE() << "no recorded state has this stamp";
        continue;
      }
      const std::vector<double>& row = *it->second;
      EXPECT_EQ(static_cast<std::uint64_t>(row[seq_col]) % decimation, 0u)
          << "not a decimated state";
      EXPECT_EQ(std::stod(f[4]), row[measured_col]);
      EXPECT_EQ(std::stod(f[5]), row[velocity_col]);
      EXPECT_EQ(std::stod(f[6]), row[effort_col]);
      if (row[measured_col] != row[true_col]) ++measured_differs;
      ++decoded;
    }
    // The encoder is noisy: the mirror carries the measured, not the true position.
    EXPECT_GT(measured_differs, decoded / 2);
    return decoded;
  }

  fs::path dir_;
  std::uint32_t domain_{0};
  std::string suffix_;
  ProcessGroup group_;
};

TEST_F(CycloneInterop, CycloneReaderDecodesJointNamesAndMeasuredPositions) {
  // Lockstep: stamps are the simulated time.
  const std::uint64_t expected = 3000 / 10 + 1;  // 100 Hz of 1 kHz: states 0, 10, …, 3000
  const Run run = RunJointWithCycloneReader(
      "lockstep", expected, {"--ros-joint-name", "shoulder", "--ros-frame-id", "base_link"});
  ASSERT_EQ(run.record.rows.size(), 3001u);
  const std::uint64_t decoded = CheckSamples(run, 0, 10, "base_link", "shoulder");
  // Reliable keep-last 10 (ROS 2's default QoS) may drop a sample the writer no
  // longer holds when it is lost on a loaded host; allow 2 % of them — 10 %
  // in instrumented builds, whose 5–15× slower reader lost 19 of 301 (6.3 %)
  // once under ASan with two tests at a time.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  constexpr std::uint64_t kDecodedPercent = 90;
#else
  constexpr std::uint64_t kDecodedPercent = 98;
#endif
  EXPECT_GE(decoded, expected * kDecodedPercent / 100) << "of " << expected << " mirrored states";
  EXPECT_LE(decoded, expected);
}

// A joint process with several lanes mirrors them all in one JointState, as
// a robot's joint_state_broadcaster does: name[i] in lane order, each joint's
// values from its own lane.
TEST_F(CycloneInterop, OneMessageCarriesEveryLaneOfTheProcessInLaneOrder) {
  const std::uint64_t expected = 3000 / 10 + 1;
  const Run run = RunJointWithCycloneReader(
      "lockstep", expected, {"--ros-joint-names", "shoulder,elbow,wrist"}, {"j1", "j2", "j3"});
  // The reader prints one line per joint of a message: the names repeat in
  // lane order, the three lines of a message share its stamp.
  const std::vector<std::string> names = {"shoulder", "elbow", "wrist"};
  std::size_t i = 0;
  std::string stamp;
  for (const std::string& line : Split(run.reader_log, '\n')) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = Split(line, ',');
    ASSERT_EQ(f.size(), 7u) << line;
    EXPECT_EQ(f[3], names[i % 3]) << "line " << i;
    if (i % 3 == 0) stamp = f[0] + "," + f[1];
    EXPECT_EQ(f[0] + "," + f[1], stamp) << "line " << i << ": one message, one stamp";
    ++i;
  }
  EXPECT_EQ(i % 3, 0u) << "every message carries all three joints";
  EXPECT_GE(i / 3, expected * 90 / 100) << "of " << expected << " mirrored states";
  for (std::size_t lane = 0; lane < 3; ++lane) {
    SCOPED_TRACE(names[lane]);
    const io::CsvTable& record = run.records.at("j" + std::to_string(lane + 1));
    ASSERT_EQ(record.rows.size(), 3001u);
    EXPECT_EQ(CheckSamples(run, 0, 10, "", names[lane], &record, true), i / 3);
  }
}

TEST_F(CycloneInterop, RealtimeMirrorIsStampedWithTheSystemClockAndNamedByLane) {
  STICTION_REQUIRE_REALTIME_HOST();
  // Real time at 50 Hz: stamps are the system clock at the scheduled tick,
  // i.e. one epoch (the wall time of state 0) plus the simulated time.
  const std::uint64_t expected = 3000 / 20 + 1;
  const Run run = RunJointWithCycloneReader("realtime", expected, {"--ros-rate-hz", "50"});
  ASSERT_EQ(run.record.rows.size(), 3001u);
  // The epoch from the first decoded sample: the recorded state with its
  // (noisy, so unique) measured position.
  std::int64_t epoch_ns = 0;
  bool found = false;
  for (const std::string& line : Split(run.reader_log, '\n')) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = Split(line, ',');
    ASSERT_EQ(f.size(), 7u) << line;
    const double position = std::stod(f[4]);
    for (const std::vector<double>& row : run.record.rows) {
      if (row[run.record.Column("measured_position_rad")] != position) continue;
      epoch_ns = std::stoll(f[0]) * 1000000000LL + std::stoll(f[1]) -
                 joint::SimTimeNs(row[run.record.Column("time_s")]);
      found = true;
      break;
    }
    break;
  }
  ASSERT_TRUE(found) << "the first decoded position is not in the record:\n" << run.reader_log;
  EXPECT_GT(epoch_ns, run.wall_start_ns) << "stamps are not on the system clock";
  EXPECT_LT(epoch_ns, run.wall_end_ns) << "stamps are not on the system clock";
  const std::uint64_t decoded = CheckSamples(run, epoch_ns, 20, "", "pd");
  // A joint stalled by a loaded host catches up on its absolute schedule in a
  // burst, and keep-last 10 then drops mirrored samples before Cyclone has
  // acknowledged them (measured: 25 of 151 after a 0.5 s stall). What this
  // test is about is the clock and the names; most samples must be there.
  EXPECT_GE(decoded, expected / 2) << "of " << expected << " mirrored states";
  EXPECT_LE(decoded, expected);
}

}  // namespace
}  // namespace stiction
