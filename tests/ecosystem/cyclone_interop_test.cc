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

#include "stiction/cli/process_group.h"
#include "stiction/core/csv_table.h"
#include "stiction/dds/test_ids.h"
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

  std::map<std::string, int> WaitAll(std::chrono::seconds bound) {
    std::map<std::string, int> status;
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (group_.running() > 0 && std::chrono::steady_clock::now() < deadline) {
      for (const ProcessGroup::Exit& e : group_.Poll()) status[e.name] = e.status;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(group_.running(), 0u) << "processes still running after the bound";
    return status;
  }

  fs::path dir_;
  std::uint32_t domain_{0};
  std::string suffix_;
  ProcessGroup group_;
};

TEST_F(CycloneInterop, CycloneReaderDecodesJointNamesAndMeasuredPositions) {
  // 3 s at 1 kHz with a noisy encoder, so the measured position (what the
  // mirror publishes) differs from the true one.
  const fs::path scenario = dir_ / "scenario.yaml";
  std::ofstream(scenario) << "name: cyclone-interop\nservo_period_s: 0.001\nduration_s: 3.0\n"
                             "steady_state_from_s: 0.5\nseed: 5\njoint: "
                          << kConfig
                          << "/joints/nominal.yaml\n"
                             "encoder: {counts_per_rev: 1048576, noise_std_rad: 1.0e-5}\n"
                             "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\n"
                             "lanes:\n  - name: pd\n    compensator: "
                          << kConfig << "/compensators/pd.yaml\n";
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
  const std::uint64_t states = 3001;                     // states 0 .. 3000
  const std::uint64_t expected = (states - 1) / 10 + 1;  // 100 Hz of 1 kHz: every 10th
  const std::string domain = std::to_string(domain_);
  const std::string udp = fastdds_xml.string();

  group_.Start("reader",
               {"/usr/bin/env", "CYCLONEDDS_URI=file://" + cyclone_xml.string(), kReader, domain,
                topic, std::to_string(expected), "60"},
               (dir_ / "reader.log").string());
  // reader.log has both streams; the samples go to their own file.
  group_.Start("joint",
               {kBinary,
                "joint",
                "--config",
                scenario.string(),
                "--lane",
                "pd",
                "--mode",
                "lockstep",
                "--domain",
                domain,
                "--topic-suffix",
                suffix_,
                "--qos",
                udp,
                "--profile",
                "udp_loopback",
                "--record",
                (dir_ / "record").string(),
                "--ros-joint-name",
                "shoulder",
                "--ros-frame-id",
                "base_link"},
               (dir_ / "joint.log").string());
  // The run starts when the controller matches; start it once Cyclone has
  // matched the mirror writer, so no mirrored state goes out before.
  ASSERT_TRUE(WaitForLog("reader", "# matched", std::chrono::seconds(30)))
      << "Cyclone never matched the mirror writer:\n"
      << ReadAll(dir_ / "reader.log") << ReadAll(dir_ / "joint.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the writer side matches too
  group_.Start("control",
               {kBinary, "control", "--config", scenario.string(), "--lane", "pd", "--mode",
                "lockstep", "--domain", domain, "--topic-suffix", suffix_, "--qos", udp,
                "--profile", "udp_loopback", "--idle-exit", "5"},
               (dir_ / "control.log").string());
  std::map<std::string, int> status = WaitAll(std::chrono::seconds(90));
  const std::string reader_log = ReadAll(dir_ / "reader.log");
  ASSERT_EQ(status["joint"], 0) << ReadAll(dir_ / "joint.log");
  ASSERT_EQ(status["reader"], 0) << reader_log;

  const core::CsvTable record =
      core::ReadCsvTable((dir_ / "record" / "pd.joint_state.csv").string());
  ASSERT_EQ(record.rows.size(), states);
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
  for (const std::string& line : Split(reader_log, '\n')) {
    if (line.empty() || line[0] == '#') continue;
    SCOPED_TRACE(line);
    const std::vector<std::string> f = Split(line, ',');
    ASSERT_EQ(f.size(), 7u);
    const std::int64_t stamp_ns = std::stoll(f[0]) * 1000000000LL + std::stoll(f[1]);
    EXPECT_GT(stamp_ns, previous_ns) << "stamps must increase";
    previous_ns = stamp_ns;
    EXPECT_EQ(f[2], "base_link");
    EXPECT_EQ(f[3], "shoulder");
    const auto it = by_stamp.find(stamp_ns);
    ASSERT_NE(it, by_stamp.end()) << "no recorded state has this stamp";
    const std::vector<double>& row = *it->second;
    EXPECT_EQ(static_cast<std::uint64_t>(row[seq_col]) % 10, 0u) << "not a decimated state";
    EXPECT_EQ(std::stod(f[4]), row[measured_col]);
    EXPECT_EQ(std::stod(f[5]), row[velocity_col]);
    EXPECT_EQ(std::stod(f[6]), row[effort_col]);
    if (row[measured_col] != row[true_col]) ++measured_differs;
    ++decoded;
  }
  // Reliable keep-last 10 (ROS 2's default QoS) may drop a sample the writer no
  // longer holds when it is lost on a loaded host; allow 2 % of them.
  EXPECT_GE(decoded, expected * 98 / 100) << "of " << expected << " mirrored states";
  EXPECT_LE(decoded, expected);
  // The encoder is noisy: the mirror carries the measured, not the true position.
  EXPECT_GT(measured_differs, expected / 2);
}

}  // namespace
}  // namespace stiction
