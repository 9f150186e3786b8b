// Faults on the wire (issue 6): peers killed and restarted, message loss in
// Fast DDS's test UDP transport, and bad commands written to a running joint
// by a rogue DataWriter. Real `stiction` processes on real Fast DDS
// participants; every wait is bounded and every process stopped by the test.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/realtime_host.h"
#include "node_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/dds/writer.h"
#include "stiction/io/csv_table.h"

namespace stiction {
namespace {

namespace fs = std::filesystem;
using nodetest::kConfig;
using nodetest::StateProbe;
using nodetest::WaitForState;
using std::chrono::milliseconds;
using std::chrono::seconds;

bool Has(std::uint64_t flags, std::uint32_t bit) { return (flags & bit) != 0; }
bool Safe(const wire::JointState& s) { return Has(s.fault_flags(), wire::kFaultSafeState); }

// The joint's --record file as columns of numbers.
struct JointRecord {
  explicit JointRecord(const std::string& path) : table(io::ReadCsvTable(path)) {}
  double At(std::size_t row, const std::string& column) const {
    return table.rows[row][table.Column(column)];
  }
  std::uint64_t Flags(std::size_t row) const {
    return static_cast<std::uint64_t>(At(row, "fault_flags"));
  }
  std::size_t size() const { return table.rows.size(); }
  io::CsvTable table;
};

// Tracking error θd − θ of a record row for the paper sine of Scenario().
double TrackingError(const JointRecord& r, std::size_t row) {
  const double t = r.At(row, "time_s");
  return 0.05 * std::sin(2.0 * M_PI * t / 6.0) - r.At(row, "true_position_rad");
}

// utime + stime of a process from /proc/<pid>/stat [clock ticks].
double CpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::size_t paren = text.rfind(')');
  if (paren == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  std::istringstream fields(text.substr(paren + 2));
  std::string field;
  double utime = 0.0;
  double stime = 0.0;
  // After "pid (comm) ": state is field 3, utime 14, stime 15.
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return utime + stime;
}

class Faults : public nodetest::NodeTest {
 protected:
  void SetUp() override {
    NodeTest::SetUp();
    dds::LoadQosProfiles(kConfig + "/qos/control_loop.xml");
  }

  std::vector<std::string> With(std::vector<std::string> args, const std::string& scenario,
                                const std::string& lane = "pd") const {
    const std::vector<std::string> common = LaneArgs(scenario, lane);
    args.insert(args.end(), common.begin(), common.end());
    return args;
  }

  // SCHED_FIFO for the real-time nodes when the test runs as root (as
  // `compare --transport dds-realtime` does): on a loaded 2-core machine a
  // joint without it can stall past the command timeout on its own.
  static std::vector<std::string> Realtime(std::vector<std::string> args) {
    args.insert(args.end(), {"--mode", "realtime"});
    if (geteuid() == 0) args.insert(args.end(), {"--rt-priority", "50"});
    return args;
  }

  // Tests that SIGKILL a peer run the loop on udp_only: on the shared-memory
  // profiles Fast DDS 2.9.1 can abort a process whose killed peer held one of
  // its shared-memory mutexes (README "Faults", a known limit of the library,
  // seen once in ~15 kills), which would fail the test for the library's bug.
  static std::vector<std::string> UdpOnly(std::vector<std::string> args) {
    args.insert(args.end(), {"--qos", kConfig + "/qos/udp_only.xml", "--profile", "udp_only"});
    return args;
  }

  // The lane's peak tracking error in process (same scenario, no transport).
  static double InProcessPeakError(const std::string& scenario) {
    const core::ScenarioParams params = config::LoadScenarioFile(scenario);
    return core::RunLane(params, params.lanes[0]).metrics.peak_error_rad;
  }

  nlohmann::json Stats(const std::string& file) {
    return nlohmann::json::parse(std::ifstream(dir_ / file));
  }
};

// The controller is killed (-9): the joint goes to its safe state within the
// command timeout and applies nothing; a new controller re-arms it after the
// re-arm rule's 10 on-time commands, and it tracks again.
TEST_F(Faults, ControllerKilledAndRestarted) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string scenario = Scenario(12.0, Lane("pd", "pd_robust.yaml"));
  const fs::path record = dir_ / "record";
  fs::create_directories(record);
  StateProbe probe(domain_, "pd", suffix_);
  Start("joint", With(UdpOnly(Realtime({"joint", "--state-readers", "2", "--command-timeout-ms",
                                        "50", "--record", record.string(), "--stats",
                                        (dir_ / "stats.json").string()})),
                      scenario));
  Start("control1", With(UdpOnly(Realtime({"control"})), scenario));

  wire::JointState s;
  ASSERT_TRUE(
      WaitForState(probe, s, seconds(30),
                   [](const wire::JointState& x) { return x.sequence() > 1000 && !Safe(x); }))
      << "joint never armed\n"
      << Log("joint");
  const std::uint64_t killed_at = s.sequence();
  ASSERT_TRUE(group_.Signal("control1", SIGKILL));
  ASSERT_TRUE(WaitForState(probe, s, seconds(5), Safe)) << Log("joint");
  EXPECT_TRUE(Has(s.fault_flags(), wire::kFaultControllerLost));
  EXPECT_EQ(s.applied_torque_nm(), 0.0);
  const std::uint64_t safe_at = s.sequence();
  const std::uint64_t applied_at_safe = s.applied_commands();

  // Nothing is applied while no controller runs.
  ASSERT_TRUE(WaitForState(probe, s, seconds(5), [&](const wire::JointState& x) {
    return x.sequence() > safe_at + 300;
  }));
  EXPECT_TRUE(Safe(s));
  EXPECT_EQ(s.applied_commands(), applied_at_safe);
  EXPECT_EQ(s.applied_torque_nm(), 0.0);

  Start("control2", With(UdpOnly(Realtime({"control"})), scenario));
  ASSERT_TRUE(WaitForState(probe, s, seconds(20),
                           [&](const wire::JointState& x) {
                             return !Safe(x) && x.applied_commands() >= applied_at_safe + 10;
                           }))
      << "the joint did not re-arm after the controller came back\n"
      << Log("joint");
  const std::uint64_t rearmed_at = s.sequence();

  const auto status = WaitAll(seconds(30));
  ASSERT_EQ(status.at("joint"), 0) << Log("joint");
  EXPECT_EQ(status.at("control2"), 0) << Log("control2");
  const nlohmann::json stats = Stats("stats.json");
  // One entry for the kill; a loaded machine can add one of its own (a stall
  // of the joint or the controller past the timeout; counted, and re-armed).
  const int entries = stats.at("safe_state_entries").get<int>();
  EXPECT_GE(entries, 1) << Log("joint");
  EXPECT_TRUE(stats.at("completed").get<bool>());

  const JointRecord r(dds::JointStateCsv(record.string(), "pd"));
  ASSERT_EQ(r.size(), 12001u);
  // From the first safe state to the re-arm, zero torque and no command applied.
  std::size_t first_safe = 0;
  for (std::size_t k = killed_at; k < r.size() && first_safe == 0; ++k) {
    if (Has(r.Flags(k), wire::kFaultSafeState)) first_safe = k;
  }
  ASSERT_GT(first_safe, 0u);
  std::size_t armed_again = 0;
  for (std::size_t k = first_safe; k < r.size() && armed_again == 0; ++k) {
    if (!Has(r.Flags(k), wire::kFaultSafeState)) armed_again = k;
  }
  ASSERT_GT(armed_again, first_safe);
  EXPECT_LE(armed_again, rearmed_at);
  for (std::size_t k = first_safe + 1; k < armed_again; ++k) {
    ASSERT_EQ(r.At(k, "applied_torque_nm"), 0.0) << "row " << k;
  }
  // (applied_commands counts accepted commands; in the safe state they are
  // accepted towards the re-arm rule but zero torque is applied.)
  EXPECT_GE(r.At(armed_again, "applied_commands"), r.At(first_safe, "applied_commands") + 10)
      << "re-armed after 10 on-time commands";
  // After the re-arm: commands applied again, torque non-zero, and once the
  // joint has caught up with the sine (1 s), tracking as before the fault:
  // within twice the lane's in-process peak error (5.3e-3 rad; real time adds
  // a period of transport delay and a loaded machine's late commands).
  ASSERT_LT(armed_again + 3000, r.size()) << "re-armed too late to check the tracking";
  EXPECT_GT(r.At(r.size() - 1, "applied_commands"), r.At(armed_again, "applied_commands") + 1000);
  double peak_torque = 0.0;
  double peak_error = 0.0;
  for (std::size_t k = armed_again + 1; k < std::min(r.size(), armed_again + 3000); ++k) {
    peak_torque = std::max(peak_torque, std::abs(r.At(k, "applied_torque_nm")));
    if (k > armed_again + 1000) peak_error = std::max(peak_error, std::abs(TrackingError(r, k)));
  }
  EXPECT_GT(peak_torque, 0.5);
  const double inproc = InProcessPeakError(scenario);
  EXPECT_LT(peak_error, 2.0 * inproc);
  std::printf(
      "[ measured ] killed at cycle %llu, safe at %zu, re-armed at %zu; peak error 1-3 s after "
      "re-arm %.3g rad (in process %.3g rad); safe-state entries %d\n",
      static_cast<unsigned long long>(killed_at), first_safe, armed_again, peak_error, inproc,
      entries);
}

// The joint is killed (-9): the controller logs that it lost the joint, within
// the liveliness lease, and idles without spinning; it stays up, answers a
// joint started again, and exits cleanly on SIGTERM.
TEST_F(Faults, JointKilled) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string scenario = Scenario(60.0, Lane("pd", "pd_robust.yaml"));
  StateProbe probe(domain_, "pd", suffix_);
  Start("joint", With(UdpOnly({"joint", "--mode", "realtime", "--state-readers", "2"}), scenario));
  Start("control", With(UdpOnly({"control", "--mode", "realtime"}), scenario));
  wire::JointState s;
  ASSERT_TRUE(WaitForState(probe, s, seconds(30), [](const wire::JointState& x) {
    return x.sequence() > 500 && !Safe(x);
  })) << Log("joint");

  const std::uint64_t killed_at = s.sequence();
  ASSERT_TRUE(group_.Signal("joint", SIGKILL));
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(WaitForLog("control", "joint lost", seconds(5))) << Log("control");
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - killed).count();
  // The controller's own measure: how long it had been without a state when
  // it noticed (this test process may itself be delayed on a loaded machine).
  // Liveliness (50 ms lease) or silence (1 s), plus its 50 ms watch period.
  const std::string text = Log("control");
  const std::size_t at = text.find("no state for ", text.find("joint lost"));
  ASSERT_NE(at, std::string::npos) << text;
  const double noticed_ms = 1e3 * std::stod(text.substr(at + 13));
  EXPECT_LE(noticed_ms, 1100.0) << text;

  const pid_t pid = group_.Pid("control");
  ASSERT_GT(pid, 0);
  const double ticks_before = CpuTicks(pid);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(seconds(2));
  const double ticks_after = CpuTicks(pid);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_fraction =
      (ticks_after - ticks_before) / static_cast<double>(sysconf(_SC_CLK_TCK)) / wall_s;
  // No busy loop: a spinning controller takes ~100 % of a core, an idle one
  // 1.5–4 % (Fast DDS's own threads; measured here, 5 runs) and 5.5 % under
  // TSan in CI. The bound sits between the two kinds, far from both, so
  // neither a loaded machine nor an instrumented build decides the outcome.
  constexpr double kIdleCpuBound = 0.25;
  EXPECT_LT(cpu_fraction, kIdleCpuBound)
      << "the idle controller uses " << cpu_fraction * 100 << " % of a core";
  EXPECT_EQ(group_.Pid("control"), pid) << "the controller keeps running\n" << Log("control");
  std::printf(
      "[ measured ] joint lost noticed %.0f ms after its last state (the test waited %.0f ms); "
      "idle CPU %.2f %% of a core\n",
      noticed_ms, waited_ms, cpu_fraction * 100.0);

  // A joint started again (from cycle 0) is answered: it arms and runs.
  Start("joint2", With(UdpOnly({"joint", "--mode", "realtime", "--state-readers", "2"}), scenario));
  // (The probe still holds the killed joint's last state, near killed_at.)
  ASSERT_TRUE(WaitForState(
      probe, s, seconds(30),
      [&](const wire::JointState& x) { return x.sequence() > killed_at + 1000 && !Safe(x); }))
      << "the controller did not answer a restarted joint\n"
      << Log("joint2") << Log("control");
  EXPECT_TRUE(WaitForLog("control", "joint is back", seconds(2))) << Log("control");

  // (On the shared-memory profile the controller aborted once in about ten
  // runs, ~10 s after the kill, "Interprocess mutex timeout when locking":
  // hence udp_only above.)
  ASSERT_TRUE(group_.Signal("control", SIGTERM));
  ASSERT_TRUE(group_.Signal("joint2", SIGTERM));
  EXPECT_EQ(WaitFor("control", seconds(15)), 0) << Log("control");
  EXPECT_EQ(WaitFor("joint2", seconds(15)), 0) << Log("joint2");
  EXPECT_NE(Log("control").find("restarted 1 time(s)"), std::string::npos) << Log("control");
}

// The recorder is killed (-9) mid-run: the lockstep loop does not notice — the
// joint's own record equals the in-process run sample for sample.
TEST_F(Faults, RecorderKilled) {
  const std::string scenario = Scenario(4.0, Lane("pd", "pd.yaml"));
  const fs::path record = dir_ / "record";
  fs::create_directories(record);
  StateProbe probe(domain_, "pd", suffix_);
  // Three state readers: controller, recorder and this probe.
  Start("joint", With({"joint", "--mode", "lockstep", "--state-readers", "3", "--record",
                       record.string(), "--stats", (dir_ / "stats.json").string()},
                      scenario));
  Start("control", With({"control", "--mode", "lockstep"}, scenario));
  Start("recorder", With({"record", "--out", (dir_ / "wire").string()}, scenario));
  wire::JointState s;
  ASSERT_TRUE(WaitForState(probe, s, seconds(30), [](const wire::JointState& x) {
    return x.sequence() > 1000;
  })) << Log("joint");
  ASSERT_TRUE(group_.Signal("recorder", SIGKILL));
  const std::uint64_t killed_at = s.sequence();
  const auto status = WaitAll(seconds(60));
  ASSERT_EQ(status.at("joint"), 0) << Log("joint");
  EXPECT_EQ(status.at("control"), 0) << Log("control");
  EXPECT_EQ(status.at("recorder"), 128 + SIGKILL);
  const nlohmann::json stats = Stats("stats.json");
  EXPECT_EQ(stats.at("cycles"), 4000);
  EXPECT_EQ(stats.at("applied_commands"), 4000);
  EXPECT_EQ(stats.at("rejected_commands"), 0);

  // The in-process run of the same scenario and lane.
  const core::ScenarioParams params = config::LoadScenarioFile(scenario);
  std::vector<core::LaneSample> inproc;
  core::RunOptions options;
  options.on_sample = [&](const core::LaneSample& x) { inproc.push_back(x); };
  core::RunLane(params, params.lanes[0], options);

  const JointRecord r(dds::JointStateCsv(record.string(), "pd"));
  ASSERT_EQ(r.size(), inproc.size() + 1);  // states 0..N
  double worst = 0.0;
  for (std::size_t k = 0; k < inproc.size(); ++k) {
    worst = std::max(worst, std::abs(r.At(k, "true_position_rad") - inproc[k].position_rad));
    // State k+1 carries the torque applied over [k, k+1].
    worst =
        std::max(worst, std::abs(r.At(k + 1, "applied_torque_nm") - inproc[k].applied_torque_nm));
  }
  EXPECT_LE(worst, 1e-12) << "recorder killed at cycle " << killed_at;
}

// 10 % of the DATA messages dropped in both directions by Fast DDS's test UDP
// transport: the real-time loop runs to the end, the loss is counted, and the
// joint does not stay in its safe state.
TEST_F(Faults, TenPercentLoss) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string scenario = Scenario(10.0, Lane("pd", "pd_robust.yaml"));
  const fs::path record = dir_ / "record";
  fs::create_directories(record);
  const std::vector<std::string> lossy = {"--qos",    kConfig + "/qos/udp_only.xml", "--profile",
                                          "udp_only", "--drop-data-percent",         "10"};
  std::vector<std::string> joint = With(
      Realtime({"joint", "--record", record.string(), "--stats", (dir_ / "stats.json").string()}),
      scenario);
  joint.insert(joint.end(), lossy.begin(), lossy.end());
  std::vector<std::string> control = With(Realtime({"control", "--idle-exit", "3"}), scenario);
  control.insert(control.end(), lossy.begin(), lossy.end());
  Start("joint", joint);
  Start("control", control);
  const auto status = WaitAll(seconds(60));
  ASSERT_EQ(status.at("joint"), 0) << Log("joint");
  EXPECT_EQ(status.at("control"), 0) << Log("control");

  const nlohmann::json j = Stats("stats.json");
  EXPECT_TRUE(j.at("completed").get<bool>());
  EXPECT_EQ(j.at("cycles"), 10000);
  const auto missing = j.at("missing_commands").get<std::uint64_t>();
  const auto late = j.at("late_commands").get<std::uint64_t>();
  const auto applied = j.at("applied_commands").get<std::uint64_t>();
  const auto sent = j.at("transport_data_messages").get<std::uint64_t>();
  const auto dropped = j.at("transport_dropped_messages").get<std::uint64_t>();
  EXPECT_GT(missing + late, 0u) << "the loss shows in the joint's counters";
  EXPECT_GT(sent, 10000u) << "every state went through the lossy transport";
  // The transport's own count: 10 % of what it was asked to send (binomial,
  // σ ≈ 0.3 % here; ±2 % is far outside chance).
  const double fraction = static_cast<double>(dropped) / static_cast<double>(sent);
  EXPECT_NEAR(fraction, 0.10, 0.02);
  EXPECT_NE(Log("control").find("fault injection dropped"), std::string::npos) << Log("control");

  const JointRecord r(dds::JointStateCsv(record.string(), "pd"));
  ASSERT_EQ(r.size(), 10001u);
  std::size_t safe_rows = 0;
  std::size_t last_safe = 0;
  double peak_error = 0.0;
  bool finite = true;
  for (std::size_t k = 0; k < r.size(); ++k) {
    for (const char* c : {"true_position_rad", "true_velocity_rad_s", "applied_torque_nm"}) {
      finite = finite && std::isfinite(r.At(k, c));
    }
    const bool safe = Has(r.Flags(k), wire::kFaultSafeState);
    if (safe) last_safe = k;
    if (k >= 1000) {
      safe_rows += safe ? 1 : 0;
      // The loss's effect on tracking: rows more than 1 s after any safe
      // state (a stall of this machine past the command timeout, counted
      // apart in safe_rows, has its own, larger error).
      if (k > last_safe + 1000) peak_error = std::max(peak_error, std::abs(TrackingError(r, k)));
    }
  }
  EXPECT_TRUE(finite);
  EXPECT_FALSE(Has(r.Flags(r.size() - 1), wire::kFaultSafeState)) << "armed at the end";
  EXPECT_LT(safe_rows, 900u) << "the joint spends most of the run armed";
  // A lost command leaves the previous torque on for another period (or a
  // few, until the reliable repair lands); for pd_robust that is a small
  // perturbation of a loop whose error is set by friction: bound, twice the
  // lane's in-process peak error (5.3e-3 rad), a fifth of the amplitude.
  const double inproc = InProcessPeakError(scenario);
  EXPECT_LT(peak_error, 2.0 * inproc);
  std::printf(
      "[ measured ] 10 %% loss: joint sent %llu DATA, dropped %llu (%.2f %%); applied %llu, late "
      "%llu, missing %llu, safe-state entries %d, safe cycles %zu; peak error %.3g rad (in "
      "process %.3g rad)\n",
      static_cast<unsigned long long>(sent), static_cast<unsigned long long>(dropped),
      fraction * 100.0, static_cast<unsigned long long>(applied),
      static_cast<unsigned long long>(late), static_cast<unsigned long long>(missing),
      j.at("safe_state_entries").get<int>(), safe_rows, peak_error, inproc);
}

// A rogue DataWriter in the test process writes bad commands to a running
// joint's command topic, one at a time: each is rejected, counted, flagged on
// the next state and never applied; the joint keeps running and exits 0.
TEST_F(Faults, WireInputRejection) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::string scenario = Scenario(8.0, Lane("pd", "pd_robust.yaml"));
  const fs::path record = dir_ / "record";
  fs::create_directories(record);
  StateProbe probe(domain_, "pd", suffix_);
  const dds::LaneTopics topics = dds::LaneTopicsFor("pd", suffix_);
  Start("joint", With(Realtime({"joint", "--state-readers", "2", "--record", record.string(),
                                "--stats", (dir_ / "stats.json").string()}),
                      scenario));
  Start("control", With(Realtime({"control"}), scenario));
  wire::JointState s;
  ASSERT_TRUE(WaitForState(probe, s, seconds(30), [](const wire::JointState& x) {
    return x.sequence() > 1000 && !Safe(x);
  })) << Log("joint");

  dds::Reader<wire::TorqueCommandPubSubType> commands(
      probe.participant(), topics.torque_command,
      {"control_loop_reader", dds::ReceiveMode::kLatestBox, {}, {}, {}});
  dds::Writer<wire::TorqueCommandPubSubType> rogue(probe.participant(), topics.torque_command,
                                                   {"control_loop_writer", {}});
  ASSERT_TRUE(rogue.WaitForReaders(2, seconds(10)));  // the joint and our own reader
  const std::uint32_t lane = dds::LaneId("pd");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    double torque_nm;
    std::int64_t answers_offset;  // relative to the newest state seen
    std::uint32_t lane_id;
    bool duplicate;  // answers the controller's newest command instead
  };
  const std::vector<Case> cases = {
      {"NaN torque", std::numeric_limits<double>::quiet_NaN(), 0, lane, false},
      {"+inf torque", inf, 0, lane, false},
      {"-inf torque", -inf, 0, lane, false},
      {"beyond twice the limit", 25.25, 0, lane, false},
      {"stale sequence", 5.555, -500, lane, false},
      {"duplicate sequence", 7.777, 0, lane, true},
      {"future sequence", 6.666, 100000, lane, false},
      {"another lane", 3.333, 0, dds::LaneId("intruder"), false},
  };
  std::uint64_t rejected = 0;
  ASSERT_TRUE(probe.Latest(s));
  rejected = s.rejected_commands();
  ASSERT_EQ(rejected, 0u);
  int resends = 0;
  std::size_t writes = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    bool counted = false;
    // A rogue sample can be overwritten in the joint's newest-command box by
    // the controller's answer before the joint takes it (both writers feed
    // one box): then it was never seen, and it is sent again. (On a loaded
    // machine this test process can also be too slow to see the count in
    // time, and a case is counted twice: hence the bounds below.)
    for (int attempt = 0; attempt < 5 && !counted; ++attempt) {
      wire::TorqueCommand cmd;
      ASSERT_TRUE(probe.Latest(s));
      std::int64_t answers = static_cast<std::int64_t>(s.sequence()) + c.answers_offset;
      if (c.duplicate) {
        // The controller's newest command, once the joint has had two more
        // cycles to apply it: its sequence number has been answered.
        wire::TorqueCommand newest;
        ASSERT_TRUE(commands.latest().Get(newest));
        ASSERT_TRUE(WaitForState(probe, s, seconds(2), [&](const wire::JointState& x) {
          return x.sequence() >= newest.answers_sequence() + 2;
        }));
        answers = static_cast<std::int64_t>(newest.answers_sequence());
      }
      cmd.answers_sequence(static_cast<std::uint64_t>(answers));
      cmd.lane_id(c.lane_id);
      cmd.torque_nm(c.torque_nm);
      ASSERT_TRUE(rogue.Write(cmd));
      ++writes;
      counted = WaitForState(probe, s, milliseconds(1000), [&](const wire::JointState& x) {
        return x.rejected_commands() > rejected;
      });
      resends += counted ? 0 : 1;
    }
    ASSERT_TRUE(counted) << Log("joint");
    rejected = s.rejected_commands();
  }

  const auto status = WaitAll(seconds(30));
  ASSERT_EQ(status.at("joint"), 0) << Log("joint");
  EXPECT_EQ(status.at("control"), 0) << Log("control");
  // Every case was rejected at least once, nothing else was (the controller
  // sends no bad commands), and no more than were written.
  const nlohmann::json j = Stats("stats.json");
  const auto total = j.at("rejected_commands").get<std::size_t>();
  EXPECT_GE(total, cases.size());
  EXPECT_LE(total, writes);
  EXPECT_TRUE(j.at("completed").get<bool>());

  const JointRecord r(dds::JointStateCsv(record.string(), "pd"));
  ASSERT_EQ(r.size(), 8001u);
  EXPECT_EQ(r.At(r.size() - 1, "rejected_commands"), static_cast<double>(total));
  std::size_t flagged = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    flagged += Has(r.Flags(k), wire::kFaultCommandRejectedLastCycle) ? 1 : 0;
    const double commanded = r.At(k, "commanded_torque_nm");
    ASSERT_TRUE(std::isfinite(commanded)) << "row " << k;
    ASSERT_LE(std::abs(r.At(k, "applied_torque_nm")), 10.0) << "row " << k;
    for (const Case& c : cases) {
      if (std::isfinite(c.torque_nm)) {
        ASSERT_NE(commanded, c.torque_nm) << c.what << " was applied at row " << k;
      }
    }
  }
  // Each rejection flags the state after it (they were sent one at a time).
  EXPECT_EQ(flagged, total);
  std::printf("[ measured ] %zu bad cases, %zu written: %zu rejected, %zu flagged, %d resent\n",
              cases.size(), writes, total, flagged, resends);
}

}  // namespace
}  // namespace stiction
