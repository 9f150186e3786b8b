// Integration tests of secure and multi-host deployment (issue 7): real
// `stiction` processes on real Fast DDS participants with DDS Security, and
// joint and controller in separate network namespaces linked by veth pairs.
//
// Security tests generate their keys with config/security/make-security.sh
// into a temp directory (never committed). Network-namespace tests create and
// delete their own namespaces (loopback and veth only); without root or
// without `ip netns` they skip and say why.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <stiction/wire/stictionPubSubTypes.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../cli/cli_test_support.h"
#include "stiction/cli/dds_compare.h"
#include "stiction/cli/process_group.h"
#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"
#include "stiction/dds/error.h"
#include "stiction/dds/lane_topics.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/test_ids.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/dds/writer.h"
#include "stiction/io/csv_table.h"

namespace stiction {
namespace {

namespace fs = std::filesystem;
using cli::ProcessGroup;
using cli::test_support::MaxAbsDifference;
using cli::test_support::ReadFile;
using cli::test_support::RunProgram;
using cli::test_support::RunResult;

const std::string kBinary = STICTION_BINARY;
const std::string kConfig = STICTION_CONFIG_DIR;
const std::string kMakeSecurity = STICTION_MAKE_SECURITY;
const std::string kLane = "pd";
// A torque no legitimate controller of the test scenario commands (the PD
// lane stays near 1 N·m) and within the joint's acceptance range.
constexpr double kRogueTorqueNm = 7.25;
const std::string kRogueTorqueText = "7.25";  // as the joint logs it

// Replaces every `from` in `text` by `to`; returns how many.
int ReplaceAll(std::string& text, const std::string& from, const std::string& to) {
  int count = 0;
  for (std::size_t p = text.find(from); p != std::string::npos;
       p = text.find(from, p + to.size())) {
    text.replace(p, from.size(), to);
    ++count;
  }
  return count;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// --- Security material, made once per test process ---------------------------

// The cell's CA and identities, and a foreign CA with the same roles. The
// foreign profiles are renamed (foreign_*) so both files load in one process.
struct SecurityMaterial {
  fs::path dir;
  std::string cell_xml;     // secure_<role>_participant/_writer/_reader
  std::string foreign_xml;  // foreign_<role>_...
  std::string error;        // non-empty: generation failed
};

const SecurityMaterial& Material() {
  static const SecurityMaterial material = [] {
    SecurityMaterial m;
    m.dir = fs::temp_directory_path() / ("stiction_security_" + std::to_string(getpid()));
    fs::remove_all(m.dir);
    fs::create_directories(m.dir);
    for (const auto& [name, ca] : {std::pair<std::string, std::string>{"cell", "stiction cell CA"},
                                   {"foreign", "foreign CA"}}) {
      const RunResult r =
          RunProgram("bash", m.dir, {kMakeSecurity, (m.dir / name).string(), "--ca-name", ca}, 60);
      if (r.exit_code != 0) {
        m.error =
            "make-security.sh " + name + " failed (" + std::to_string(r.exit_code) + "): " + r.err;
        return m;
      }
    }
    m.cell_xml = (m.dir / "cell" / "secure.xml").string();
    std::string foreign = ReadFile(m.dir / "foreign" / "secure.xml");
    ReplaceAll(foreign, "\"secure_", "\"foreign_");                  // profile names
    ReplaceAll(foreign, ">stiction_secure_", ">stiction_foreign_");  // transport ids
    m.foreign_xml = (m.dir / "foreign" / "foreign.xml").string();
    std::ofstream(m.foreign_xml) << foreign;
    return m;
  }();
  return material;
}

// Deletes the generated keys when the test process ends.
class SecurityCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("stiction_security_" + std::to_string(getpid())),
                   ec);
  }
};
const auto* const kSecurityCleanup = ::testing::AddGlobalTestEnvironment(new SecurityCleanup);

// --- Network namespaces ------------------------------------------------------

std::string IpBinary() { return cli::FindProgram("ip"); }

// Why network-namespace tests cannot run here ("" if they can).
std::string NetnsUnavailableReason(const fs::path& dir) {
  if (geteuid() != 0) {
    return "not running as root: creating network namespaces needs CAP_SYS_ADMIN (CI runs as "
           "root)";
  }
  if (IpBinary().empty()) return "no `ip` binary (package iproute2)";
  const std::string probe = "stiction-" + std::to_string(getpid()) + "-probe";
  const RunResult add = RunProgram(IpBinary(), dir, {"netns", "add", probe}, 10);
  if (add.exit_code != 0) return "`ip netns add` failed: " + Trim(add.err);
  RunProgram(IpBinary(), dir, {"netns", "del", probe}, 10);
  return "";
}

// Runs `ip ARGS...` (bounded); throws with its stderr if it fails.
void Ip(const fs::path& dir, const std::vector<std::string>& args) {
  const RunResult r = RunProgram(IpBinary(), dir, args, 10);
  if (r.exit_code != 0) {
    std::string command = "ip";
    for (const std::string& a : args) command += " " + a;
    throw std::runtime_error(command + " failed (" + std::to_string(r.exit_code) +
                             "): " + Trim(r.err));
  }
}

// RAII network namespace "stiction-<pid>-<tag>" with its loopback up; deleted
// (with the veth ends inside it) on destruction, also when a test fails.
class NetworkNamespace {
 public:
  NetworkNamespace(fs::path dir, const std::string& tag)
      : dir_(std::move(dir)), name_("stiction-" + std::to_string(getpid()) + "-" + tag) {
    RunProgram(IpBinary(), dir_, {"netns", "del", name_}, 10);  // a leftover of a crashed run
    Ip(dir_, {"netns", "add", name_});
    try {
      Ip(dir_, {"-n", name_, "link", "set", "lo", "up"});
    } catch (...) {
      RunProgram(IpBinary(), dir_, {"netns", "del", name_}, 10);
      throw;
    }
  }
  ~NetworkNamespace() { RunProgram(IpBinary(), dir_, {"netns", "del", name_}, 10); }
  NetworkNamespace(const NetworkNamespace&) = delete;
  NetworkNamespace& operator=(const NetworkNamespace&) = delete;

  const std::string& name() const { return name_; }
  // `argv` run inside this namespace.
  std::vector<std::string> Exec(const std::vector<std::string>& argv) const {
    return cli::InNetworkNamespace(name_, argv);
  }

 private:
  fs::path dir_;
  std::string name_;
};

// A /24 per test process, "10.<a>.<b>.", from the pid (namespaces isolate
// runs anyway; this keeps addresses distinct in logs of parallel runs).
std::string SubnetPrefix() {
  const unsigned pid = static_cast<unsigned>(getpid());
  return "10." + std::to_string(100 + (pid >> 8) % 100) + "." + std::to_string(pid & 0xff) + ".";
}

// A veth pair from namespace `a` (interface `if_a`) to namespace `b`
// (`if_b`). Addresses: `addr_a` on if_a unless empty; if_b gets `addr_b`
// unless empty. Deleted with either namespace.
void Veth(const fs::path& dir, const NetworkNamespace& a, const std::string& if_a,
          const std::string& addr_a, const NetworkNamespace& b, const std::string& if_b,
          const std::string& addr_b) {
  Ip(dir, {"link", "add", if_a, "netns", a.name(), "type", "veth", "peer", "name", if_b, "netns",
           b.name()});
  if (!addr_a.empty()) Ip(dir, {"-n", a.name(), "addr", "add", addr_a + "/24", "dev", if_a});
  if (!addr_b.empty()) Ip(dir, {"-n", b.name(), "addr", "add", addr_b + "/24", "dev", if_b});
  Ip(dir, {"-n", a.name(), "link", "set", if_a, "up"});
  Ip(dir, {"-n", b.name(), "link", "set", if_b, "up"});
}

// --- Test fixture ----------------------------------------------------------

class Deployment : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("stiction_deployment_" + std::to_string(getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "nodes");  // the nodes' --record directory
    domain_ = dds::PidBasedDomainId(11);
    suffix_ = dds::PidTopicSuffix();
  }
  void TearDown() override {
    group_.StopAll();
    namespaces_.clear();  // after the processes inside them stopped, before dir_ goes
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }

  // A short PD scenario (the paper's joint and trajectory) with absolute paths.
  std::string Scenario(double duration_s) {
    std::ostringstream y;
    y << "name: deployment-test\nservo_period_s: 0.001\nduration_s: " << duration_s
      << "\nsteady_state_from_s: 0.5\nseed: 5\njoint: " << kConfig
      << "/joints/nominal.yaml\n"
         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\nlanes:\n"
         "  - name: "
      << kLane << "\n    compensator: " << kConfig << "/compensators/pd.yaml\n";
    const std::string path = (dir_ / "scenario.yaml").string();
    std::ofstream(path) << y.str();
    return path;
  }

  // The node command line: the binary, logging, then `args`.
  static std::vector<std::string> Node(const std::vector<std::string>& args) {
    std::vector<std::string> all = {kBinary, "--log-level", "info"};
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }

  // Lockstep joint and controller arguments on `qos`; both record into
  // dir_/nodes (the joint's record is its applied-torque log). The joint
  // starts once `state_readers` readers of its state are matched.
  std::vector<std::string> JointArgs(const std::string& scenario, const std::string& qos,
                                     const std::string& profile, int state_readers = 1) {
    return Args({"joint", "--mode", "lockstep", "--stats", (dir_ / "joint_stats.json").string(),
                 "--state-readers", std::to_string(state_readers)},
                scenario, qos, profile);
  }
  std::vector<std::string> ControlArgs(const std::string& scenario, const std::string& qos,
                                       const std::string& profile) {
    return Args({"control", "--mode", "lockstep", "--idle-exit", "5"}, scenario, qos, profile);
  }
  std::vector<std::string> Args(std::vector<std::string> head, const std::string& scenario,
                                const std::string& qos, const std::string& profile) {
    for (const std::string& a :
         {std::string("--config"), scenario, std::string("--lane"), kLane, std::string("--domain"),
          std::to_string(domain_), std::string("--qos"), qos, std::string("--profile"), profile,
          std::string("--topic-suffix"), suffix_, std::string("--record"),
          (dir_ / "nodes").string(), std::string("--startup-timeout"), std::string("30")}) {
      head.push_back(a);
    }
    return head;
  }

  // Waits (bounded) for every started process to exit; returns name → status.
  std::map<std::string, int> WaitAll(std::chrono::seconds bound) {
    std::map<std::string, int> status = group_.WaitAll(bound);
    EXPECT_EQ(group_.running(), 0u) << "processes still running after the bound";
    return status;
  }

  std::string Log(const std::string& name) { return ReadFile(dir_ / (name + ".log")); }

  void Start(const std::string& name, const std::vector<std::string>& argv) {
    group_.Start(name, argv, (dir_ / (name + ".log")).string());
  }

  // Runs the joint and the controller (argv already built) and expects both
  // to finish the lockstep run.
  void RunLoop(const std::vector<std::string>& joint, const std::vector<std::string>& control,
               std::chrono::seconds bound = std::chrono::seconds(120)) {
    Start("joint", joint);
    Start("control", control);
    auto status = WaitAll(bound);
    ASSERT_EQ(status["joint"], 0) << Log("joint");
    ASSERT_EQ(status["control"], 0) << Log("control");
  }

  // The lane CSV of the in-process run of `scenario`.
  fs::path InProcessLane(const std::string& scenario) {
    const fs::path out = dir_ / "inproc";
    const RunResult r =
        RunProgram(kBinary, dir_, {"compare", "--scenario", scenario, "--out", out.string()}, 120);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out / (kLane + ".csv");
  }

  // Rebuilds the lane from the nodes' records (as `compare --transport
  // dds-lockstep` does) and expects it sample for sample equal to the
  // in-process run.
  void ExpectRecordsEqualInProcess(const std::string& scenario) {
    const core::ScenarioParams params = config::LoadScenarioFile(scenario);
    const fs::path dds_csv = dir_ / "dds_lane.csv";
    cli::LaneFromRecording(params, params.lanes.at(0), (dir_ / "nodes").string(), dds_csv.string(),
                           false);
    const io::CsvTable a = io::ReadCsvTable(InProcessLane(scenario).string());
    const io::CsvTable b = io::ReadCsvTable(dds_csv.string());
    ASSERT_EQ(a.columns, b.columns);
    ASSERT_EQ(a.rows.size(), params.Cycles());
    ASSERT_EQ(b.rows.size(), a.rows.size());
    EXPECT_LE(MaxAbsDifference(a, b), 1e-12);
  }

  nlohmann::json JointStats() {
    return nlohmann::json::parse(std::ifstream(dir_ / "joint_stats.json"));
  }

  // A network namespace owned by the test: deleted after TearDown stopped
  // the processes running in it.
  NetworkNamespace& AddNamespace(const std::string& tag) {
    namespaces_.push_back(std::make_unique<NetworkNamespace>(dir_, tag));
    return *namespaces_.back();
  }

  fs::path dir_;
  std::uint32_t domain_{0};
  std::string suffix_;
  std::vector<std::unique_ptr<NetworkNamespace>> namespaces_;  // destroyed after group_
  ProcessGroup group_;
};

// --- Security --------------------------------------------------------------

class Security : public Deployment {
 protected:
  void SetUp() override {
    Deployment::SetUp();
    ASSERT_TRUE(Material().error.empty()) << Material().error;
  }

  // How many traces of a rogue's command (kRogueTorqueNm) the joint left: the
  // cycles of its record that applied or were commanded that torque, plus the
  // rejected commands with that torque in its log (it logs the first 10).
  // Counting rejections by torque, not in total: under load the legitimate
  // controller's answer to a resent state is a rejected duplicate too.
  int RogueTracesAtJoint() {
    int traces = 0;
    const io::CsvTable states =
        io::ReadCsvTable(dds::JointStateCsv((dir_ / "nodes").string(), kLane));
    const std::size_t applied = states.Column("applied_torque_nm");
    const std::size_t commanded = states.Column("commanded_torque_nm");
    for (const std::vector<double>& row : states.rows) {
      traces += (row[applied] == kRogueTorqueNm || row[commanded] == kRogueTorqueNm) ? 1 : 0;
    }
    for (const std::string& line : cli::test_support::Lines(Log("joint"))) {
      traces += (line.find("rejected") != std::string::npos &&
                 line.find("torque " + kRogueTorqueText) != std::string::npos)
                    ? 1
                    : 0;
    }
    return traces;
  }
};

TEST_F(Security, SecureLockstepLoopEqualsInProcess) {
  const std::string scenario = Scenario(2.0);
  const std::string qos = Material().cell_xml;
  RunLoop(Node(JointArgs(scenario, qos, "secure_joint")),
          Node(ControlArgs(scenario, qos, "secure_controller")));
  ExpectRecordsEqualInProcess(scenario);
}

// A participant that tries to read the joint's state and drive it: a reader
// on joint_state, and a writer that sends commands answering every sequence
// number with kRogueTorqueNm until stopped.
class Rogue {
 public:
  Rogue(std::uint32_t domain, const std::string& participant_profile,
        const std::string& writer_profile, const std::string& reader_profile,
        const std::string& suffix)
      : log_(std::make_shared<spdlog::logger>("rogue",
                                              std::make_shared<spdlog::sinks::null_sink_mt>())),
        participant_({domain, participant_profile, ""}, log_),
        reader_(participant_, dds::LaneTopicsFor(kLane, suffix).joint_state,
                {reader_profile, dds::ReceiveMode::kLatestBox, {}, {}, {}}),
        writer_(participant_, dds::LaneTopicsFor(kLane, suffix).torque_command,
                {writer_profile, {}}) {
    thread_ = std::thread([this] {
      wire::TorqueCommand cmd;
      cmd.lane_id(dds::LaneId(kLane));
      cmd.torque_nm(kRogueTorqueNm);
      std::uint64_t k = 0;
      while (!stop_.load()) {
        cmd.answers_sequence(k);
        if (writer_.Write(cmd)) ++written_;
        k = (k + 1) % 4000;
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
    });
  }
  ~Rogue() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t states_received() const { return reader_.counters().samples_received.load(); }
  int matched_writers() const { return reader_.MatchedWriters(); }
  int matched_readers() const { return writer_.MatchedReaders(); }
  std::uint64_t written() const { return written_.load(); }

 private:
  std::shared_ptr<spdlog::logger> log_;
  dds::Participant participant_;
  dds::Reader<wire::JointStatePubSubType> reader_;
  dds::Writer<wire::TorqueCommandPubSubType> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  std::thread thread_;
};

TEST_F(Security, UnauthenticatedParticipantCannotReadOrDriveTheJoint) {
  // Two rogues during one secure run: one without certificates (the plain
  // control-loop profile), one with valid-looking certificates of another CA.
  dds::LoadQosProfiles(kConfig + "/qos/control_loop.xml");
  dds::LoadQosProfiles(Material().foreign_xml);
  Rogue plain(domain_, "control_loop_participant", "control_loop_writer", "control_loop_reader",
              suffix_);
  Rogue foreign(domain_, "foreign_controller_participant", "foreign_controller_writer",
                "foreign_controller_reader", suffix_);

  const std::string scenario = Scenario(4.0);
  const std::string qos = Material().cell_xml;
  RunLoop(Node(JointArgs(scenario, qos, "secure_joint")),
          Node(ControlArgs(scenario, qos, "secure_controller")));

  for (const Rogue* rogue : {&plain, &foreign}) {
    SCOPED_TRACE(rogue == &plain ? "no certificates" : "certificates of another CA");
    EXPECT_GT(rogue->written(), 1000u) << "the rogue kept sending during the run";
    EXPECT_EQ(rogue->states_received(), 0u) << "read the joint's state";
    EXPECT_EQ(rogue->matched_writers(), 0);
    EXPECT_EQ(rogue->matched_readers(), 0);
  }
  // Nothing of the rogues reached the joint: none of their commands was
  // applied or even rejected, and the loop equals the in-process run.
  EXPECT_EQ(RogueTracesAtJoint(), 0);
  ExpectRecordsEqualInProcess(scenario);
}

// The rogue above is a real attacker: against a joint without security it
// reads the state, and its commands reach the joint (most are rejected as
// answering another cycle; a few may be applied). Guards the test above against
// a rogue that is silent for another reason.
TEST_F(Security, SameRogueReachesAJointWithoutSecurity) {
  const std::string qos = kConfig + "/qos/control_loop.xml";
  dds::LoadQosProfiles(qos);
  Rogue plain(domain_, "control_loop_participant", "control_loop_writer", "control_loop_reader",
              suffix_);
  const std::string scenario = Scenario(2.0);
  // The joint starts only when the rogue's reader is matched too (a bounded
  // discovery wait, not a race with the 2 s run: under ASan the rogue once
  // matched only after the run had ended).
  RunLoop(Node(JointArgs(scenario, qos, "control_loop", 2)),
          Node(ControlArgs(scenario, qos, "control_loop")));
  EXPECT_GT(plain.states_received(), 0u);
  EXPECT_GT(RogueTracesAtJoint(), 0);
}

TEST_F(Security, RecorderRoleCanReadButCannotWriteCommands) {
  const std::string qos = Material().cell_xml;
  dds::LoadQosProfiles(qos);
  auto log = std::make_shared<spdlog::logger>("recorder-role",
                                              std::make_shared<spdlog::sinks::null_sink_mt>());
  dds::Participant recorder({domain_, "secure_recorder_participant", ""}, log);
  // The recorder's permissions allow no publication: Fast DDS's
  // Access-Permissions plugin refuses to create the command writer.
  try {
    dds::Writer<wire::TorqueCommandPubSubType> writer(
        recorder, dds::LaneTopicsFor(kLane, suffix_).torque_command,
        {"secure_controller_writer", {}});
    ADD_FAILURE() << "a recorder-role participant created a torque-command writer";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create a DataWriter on topic"), std::string::npos)
        << e.what();
  }
  // ...while its identity is valid: it does read the joint's state.
  dds::Reader<wire::JointStatePubSubType> states(
      recorder, dds::LaneTopicsFor(kLane, suffix_).joint_state,
      {"secure_recorder_reader", dds::ReceiveMode::kLatestBox, {}, {}, {}});
  const std::string scenario = Scenario(2.0);
  // The joint starts when both the controller and this reader are matched.
  RunLoop(Node(JointArgs(scenario, qos, "secure_joint", 2)),
          Node(ControlArgs(scenario, qos, "secure_controller")));
  EXPECT_GT(states.counters().samples_received.load(), 0u);
  ExpectRecordsEqualInProcess(scenario);
}

TEST_F(Security, MissingCertificateIsAOneLineErrorBeforeAnythingStarts) {
  std::string xml = ReadFile(Material().cell_xml);
  ASSERT_EQ(ReplaceAll(xml, "/joint/cert.pem", "/joint/missing.pem"), 1);
  const std::string qos = (dir_ / "secure_missing.xml").string();
  std::ofstream(qos) << xml;
  const RunResult r =
      RunProgram(kBinary, dir_,
                 {"joint", "--config", Scenario(1.0), "--lane", kLane, "--domain",
                  std::to_string(domain_), "--qos", qos, "--profile", "secure_joint"},
                 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  int ours = 0;
  for (const std::string& line : cli::test_support::Lines(r.err)) {
    if (line.rfind("stiction: error: ", 0) != 0) continue;
    ++ours;
    EXPECT_NE(line.find("secure_joint_participant"), std::string::npos) << line;
    EXPECT_NE(line.find("dds.sec.auth.builtin.PKI-DH.identity_certificate"), std::string::npos)
        << line;
    EXPECT_NE(line.find("missing.pem' (No such file or directory"), std::string::npos) << line;
  }
  EXPECT_EQ(ours, 1) << r.err;
}

// --- Multi-host: network namespaces ------------------------------------------

class Multihost : public Deployment {
 protected:
  void SetUp() override {
    Deployment::SetUp();
    const std::string reason = NetnsUnavailableReason(dir_);
    if (!reason.empty()) GTEST_SKIP() << reason;
  }
};

TEST_F(Multihost, UdpOnlyAcrossNamespacesEqualsInProcess) {
  const std::string net = SubnetPrefix();
  const std::string tag = std::to_string(getpid());
  const NetworkNamespace& a = AddNamespace("joint");
  const NetworkNamespace& b = AddNamespace("control");
  Veth(dir_, a, "sj" + tag, net + "1", b, "sc" + tag, net + "2");
  // SPDP announces to a multicast group: route it over the veth link.
  Ip(dir_, {"-n", a.name(), "route", "add", "224.0.0.0/4", "dev", "sj" + tag});
  Ip(dir_, {"-n", b.name(), "route", "add", "224.0.0.0/4", "dev", "sc" + tag});

  const std::string scenario = Scenario(2.0);
  const std::string qos = kConfig + "/qos/udp_only.xml";
  RunLoop(a.Exec(Node(JointArgs(scenario, qos, "udp_only"))),
          b.Exec(Node(ControlArgs(scenario, qos, "udp_only"))));
  ExpectRecordsEqualInProcess(scenario);
}

TEST_F(Multihost, DiscoveryServerWithoutMulticastEqualsInProcess) {
  const std::string net = SubnetPrefix();
  const std::string tag = std::to_string(getpid());
  const NetworkNamespace& a = AddNamespace("joint");
  const NetworkNamespace& b = AddNamespace("control");
  const NetworkNamespace& s = AddNamespace("server");
  // One link layer: a bridge in the server's namespace, a veth to each node.
  const std::string bridge = "sb" + tag;
  Ip(dir_, {"-n", s.name(), "link", "add", bridge, "type", "bridge"});
  Veth(dir_, a, "sj" + tag, net + "1", s, "tj" + tag, "");
  Veth(dir_, b, "sc" + tag, net + "2", s, "tc" + tag, "");
  Ip(dir_, {"-n", s.name(), "link", "set", "tj" + tag, "master", bridge});
  Ip(dir_, {"-n", s.name(), "link", "set", "tc" + tag, "master", bridge});
  Ip(dir_, {"-n", s.name(), "addr", "add", net + "3/24", "dev", bridge});
  Ip(dir_, {"-n", s.name(), "link", "set", bridge, "up"});
  // Multicast off on every interface, and no multicast route anywhere.
  for (const auto& [ns, dev] : std::vector<std::pair<const NetworkNamespace*, std::string>>{
           {&a, "sj" + tag}, {&b, "sc" + tag}, {&s, "tj" + tag}, {&s, "tc" + tag}, {&s, bridge}}) {
    Ip(dir_, {"-n", ns->name(), "link", "set", "dev", dev, "multicast", "off"});
  }

  // The shipped client profile, pointed at the server's address.
  std::string xml = ReadFile(kConfig + "/qos/discovery_client.xml");
  const std::string from = "<address>127.0.0.1</address>";
  const std::string to = "<address>" + net + "3</address>";
  ASSERT_GE(ReplaceAll(xml, from, to), 1);
  const std::string qos = (dir_ / "discovery_client.xml").string();
  std::ofstream(qos) << xml;

  // `fastdds discovery -i 0` runs this server as a child process; started
  // directly so that ProcessGroup's SIGTERM reaches the server itself.
  const std::string server = cli::FindProgram("fast-discovery-server");
  ASSERT_FALSE(server.empty()) << "fast-discovery-server not found (package fastdds-tools)";
  Start("server", s.Exec({server, "-i", "0", "-l", net + "3", "-p", "11811"}));
  const std::string scenario = Scenario(2.0);
  Start("joint", a.Exec(Node(JointArgs(scenario, qos, "discovery_client"))));
  Start("control", b.Exec(Node(ControlArgs(scenario, qos, "discovery_client"))));
  std::map<std::string, int> status;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (status.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    for (const ProcessGroup::Exit& e : group_.Poll()) status[e.name] = e.status;
    ASSERT_EQ(status.count("server"), 0u) << "the discovery server exited\n" << Log("server");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(status["joint"], 0) << Log("joint");
  ASSERT_EQ(status["control"], 0) << Log("control");
  group_.StopAll();
  ExpectRecordsEqualInProcess(scenario);
}

}  // namespace
}  // namespace stiction
