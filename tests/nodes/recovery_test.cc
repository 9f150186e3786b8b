// Real-time recovery (issue 13): every lane survives a stall of its joint or
// its controller (injected by the nodes' own --inject-stall-ms, or SIGSTOP /
// SIGCONT from this test), and a killed and restarted peer. Real `stiction`
// processes, SCHED_FIFO when run as root; each lane's joint record (its
// --record CSV, one row per cycle) is checked against the in-process run:
//   - armed again within 1 s of the stall's end, and armed at the end;
//   - peak |θd − θ| over the last full trajectory period (12–18 s) within
//     1.5× the in-process peak, or the in-process peak plus 10 counts of a
//     2^20 encoder if that is larger (the model lane: kJitterFloorCounts);
//   - no run of more than 100 consecutive rejected commands;
//   - at most one unplanned safe state later in the run (kUnplannedRecoveryS).
// Lanes run two at a time without a recorder: on 2 cores a real-time lane
// costs about 0.85 of a core (README "Real-time capacity"). In CI each stall
// case runs one of the three lane groups (every group gets one joint and one
// controller stall; each group is 18 s of wall time, alone on the machine);
// STICTION_RECOVERY_ALL_GROUPS=1 runs every group in every case
// (scripts/bench-recovery.sh does).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../support/realtime_host.h"
#include "node_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/io/csv_table.h"
#include "stiction/wire/stiction.h"

namespace stiction {
namespace {

namespace fs = std::filesystem;
using nodetest::kConfig;
using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr double kDurationS = 18.0;
constexpr double kStallAtS = 8.0;
constexpr double kWindowFromS = 12.0;  // the last full period of the 6 s sine
constexpr double kEncoderCountRad = 2.0 * M_PI / 1048576.0;
// The model lane's in-process peak (3.6 µrad) is below one count; in real
// time a late command at a velocity reversal adds a few counts whatever the
// stall: measured 3.6–9.2 µrad in runs without one, 19.6 µrad after a 100 ms
// joint stall that caused no safe state. The floor, 10 counts (60 µrad), is
// still 1.2 % of the PD lane's peak.
constexpr double kJitterFloorCounts = 10.0;
// An unplanned safe state later in the run (the machine stalling on its own:
// seen in about one lane-run in ten while the other core compiled, none on
// an idle machine in most runs) gets the injected stall's own allowance: its
// next 1.5 s are left out of the peak, and the line printed says so.
constexpr double kUnplannedRecoveryS = 1.5;

struct LaneDef {
  std::string name;
  std::string file;
};
// Two lanes per run, every lane of the paper scenario once (pd twice: a lane
// never runs alone). Measured here: srwnn-tuned alone in a run (one joint and
// one controller on 2 cores) failed its peak-error bound in 6 of 8 runs
// (1.6–88× its in-process peak, commands at the torque limit, no safe state),
// paired with another lane in 9 of 9 runs it did not. On this VM an idle
// vCPU wakes late, so an otherwise idle machine delays the answers of the
// lane at kv·Ts/M = 2 into instability; a second lane keeps both busy. That
// is a defect of the real-time loop on idle machines (README "Recovery"),
// not of recovery, which these tests measure.
const std::vector<std::vector<LaneDef>> kLaneGroups = {
    {{"pd", "pd.yaml"}, {"srwnn-tuned", "srwnn_tuned.yaml"}},
    {{"pd-robust", "pd_robust.yaml"}, {"model", "model_lugre.yaml"}},
    {{"srwnn", "srwnn_paper.yaml"}, {"pd", "pd.yaml"}}};

// The groups a case runs: its own (CI), or all of them.
std::vector<std::vector<LaneDef>> GroupsFor(std::size_t own_group) {
  if (std::getenv("STICTION_RECOVERY_ALL_GROUPS") != nullptr) return kLaneGroups;
  return {kLaneGroups.at(own_group)};
}

// What one lane's joint record says about its recovery.
struct LaneRecovery {
  double peak_error_rad{0.0};  // over [kWindowFromS, end]
  double inproc_peak_error_rad{0.0};
  /// Seconds from the stall's end to the start of the first 0.5 s without a
  /// safe state (0: the lane never left; NaN: never armed for 0.5 s again).
  double rearmed_after_s{std::nan("")};
  int later_safe_entries{0};  // safe-state entries after that (machine hiccups)
  /// Peak over the window with the kUnplannedRecoveryS after each later
  /// safe-state entry left out (peak_error_rad is over the window without
  /// them); the same as peak_error_rad when there were none.
  double peak_error_all_rad{0.0};
  double peak_commanded_nm{0.0};  // after the stall
  std::uint64_t longest_rejected_run{0};
  bool armed_at_end{false};
  std::size_t rows{0};
};

class Recovery : public nodetest::NodeTest {
 protected:
  std::string GroupScenario(const std::vector<LaneDef>& lanes) {
    std::string yaml;
    for (const LaneDef& l : lanes) yaml += Lane(l.name, l.file);
    return ScenarioAt(lanes, yaml);
  }

  std::string ScenarioAt(const std::vector<LaneDef>& lanes, const std::string& lane_yaml) {
    std::ostringstream y;
    y << "name: recovery-test\nservo_period_s: 0.001\nduration_s: " << kDurationS
      << "\nsteady_state_from_s: " << kWindowFromS << "\nseed: 1\njoint: " << kConfig
      << "/joints/nominal.yaml\n"
         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\nlanes:\n"
      << lane_yaml;
    const std::string path = (dir_ / ("scenario_" + lanes.front().name + ".yaml")).string();
    std::ofstream(path) << y.str();
    return path;
  }

  static std::vector<std::string> Realtime(std::vector<std::string> args) {
    args.insert(args.end(), {"--mode", "realtime"});
    if (geteuid() == 0) args.insert(args.end(), {"--rt-priority", "50"});
    return args;
  }

  // For the tests that SIGKILL a peer: the loop on udp_only (see
  // Faults::UdpOnly in fault_test.cc: Fast DDS 2.9.1's shared-memory abort).
  static std::vector<std::string> UdpOnly(std::vector<std::string> args = {}) {
    args.insert(args.end(), {"--qos", kConfig + "/qos/udp_only.xml", "--profile", "udp_only"});
    return args;
  }

  std::vector<std::string> JointArgs(const std::string& scenario, const std::string& lane,
                                     const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = Realtime({"joint", "--state-readers", "1", "--record",
                                           (dir_ / "nodes").string(), "--startup-timeout", "30"});
    const auto common = LaneArgs(scenario, lane);
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::vector<std::string> ControlArgs(const std::string& scenario, const std::string& lane,
                                       const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = Realtime({"control", "--idle-exit", "10"});
    const auto common = LaneArgs(scenario, lane);
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  static std::vector<std::string> Stall(double ms) {
    return {"--inject-stall-ms", std::to_string(ms), "--inject-stall-at-s",
            std::to_string(kStallAtS)};
  }

  // Starts every lane's joint and controller (with `extra` flags for both)
  // and returns about kStallAtS s after they are all running.
  void StartLanesAndWaitForTheStallTime(const std::vector<LaneDef>& lanes,
                                        const std::string& scenario,
                                        const std::vector<std::string>& extra) {
    for (const LaneDef& l : lanes) {
      Start("joint " + l.name, JointArgs(scenario, l.name, extra));
      Start("control " + l.name, ControlArgs(scenario, l.name, extra));
    }
    for (const LaneDef& l : lanes) {
      ASSERT_TRUE(WaitForLog("joint " + l.name, "peers matched, running", seconds(30)))
          << Log("joint " + l.name);
    }
    std::this_thread::sleep_for(milliseconds(static_cast<int>(kStallAtS * 1e3)));
  }

  // Waits for every process to end (bounded) and expects clean exits.
  void ExpectAllFinish() {
    const auto status = WaitAll(seconds(static_cast<int>(kDurationS) + 40));
    for (const auto& [name, code] : status) {
      EXPECT_EQ(code, 0) << name << " exited " << code << "\n" << Log(name);
    }
  }

  // Reads lane `lane`'s joint record and measures its recovery from a stall
  // that ended at `stall_end_s` of simulated time.
  LaneRecovery Measure(const std::string& scenario, const std::string& lane, double stall_end_s) {
    LaneRecovery r;
    const core::ScenarioParams params = config::LoadScenarioFile(scenario);
    for (const core::LaneSpec& spec : params.lanes) {
      if (spec.name == lane)
        r.inproc_peak_error_rad = core::RunLane(params, spec).metrics.peak_error_rad;
    }
    const io::CsvTable t = io::ReadCsvTable(dds::JointStateCsv((dir_ / "nodes").string(), lane));
    const std::size_t time = t.Column("time_s");
    const std::size_t pos = t.Column("true_position_rad");
    const std::size_t flags = t.Column("fault_flags");
    const std::size_t rejected = t.Column("rejected_commands");
    const std::size_t commanded = t.Column("commanded_torque_nm");
    r.rows = t.rows.size();
    std::uint64_t run = 0;
    double previous_rejected = 0.0;
    double armed_since = -1.0;
    bool was_safe = false;
    double excluded_until_s = -1.0;
    for (const std::vector<double>& row : t.rows) {
      const double s = row[time];
      const bool safe = (static_cast<std::uint64_t>(row[flags]) & wire::kFaultSafeState) != 0;
      if (s >= stall_end_s && std::isnan(r.rearmed_after_s)) {
        if (safe) {
          armed_since = -1.0;
        } else if (armed_since < 0.0) {
          armed_since = s;
        } else if (s - armed_since >= 0.5) {
          r.rearmed_after_s = std::max(0.0, armed_since - stall_end_s);
        }
      } else if (!std::isnan(r.rearmed_after_s) && safe && !was_safe) {
        ++r.later_safe_entries;
        excluded_until_s = s + kUnplannedRecoveryS;
      }
      was_safe = safe;
      if (s >= stall_end_s)
        r.peak_commanded_nm = std::max(r.peak_commanded_nm, std::abs(row[commanded]));
      run = row[rejected] > previous_rejected ? run + 1 : 0;
      previous_rejected = row[rejected];
      r.longest_rejected_run = std::max(r.longest_rejected_run, run);
      if (s >= kWindowFromS) {
        const double error = std::abs(0.05 * std::sin(2.0 * M_PI * s / 6.0) - row[pos]);
        r.peak_error_all_rad = std::max(r.peak_error_all_rad, error);
        if (s > excluded_until_s) r.peak_error_rad = std::max(r.peak_error_rad, error);
      }
    }
    if (!t.rows.empty()) {
      r.armed_at_end =
          (static_cast<std::uint64_t>(t.rows.back()[flags]) & wire::kFaultSafeState) == 0;
    }
    return r;
  }

  // The rule for one lane, and a line for the closing note.
  void ExpectRecovered(const std::string& what, const std::string& lane, const LaneRecovery& r) {
    const double bound = std::max(1.5 * r.inproc_peak_error_rad,
                                  r.inproc_peak_error_rad + kJitterFloorCounts * kEncoderCountRad);
    std::printf(
        "[ measured ] %s lane %s: armed %.3f s after the stall's end (later safe-state entries "
        "%d), peak error %.3e rad (in process %.3e, ratio %.2f; %.3e with the later entries), "
        "peak |τ| after the stall %.3f N·m (limit 10), longest rejected run %llu\n",
        what.c_str(), lane.c_str(), r.rearmed_after_s, r.later_safe_entries, r.peak_error_rad,
        r.inproc_peak_error_rad, r.peak_error_rad / r.inproc_peak_error_rad, r.peak_error_all_rad,
        r.peak_commanded_nm, static_cast<unsigned long long>(r.longest_rejected_run));
    std::fflush(stdout);
    EXPECT_EQ(r.rows, static_cast<std::size_t>(kDurationS * 1000.0) + 1) << what << " " << lane;
    EXPECT_TRUE(r.armed_at_end) << what << " " << lane;
    EXPECT_LE(r.rearmed_after_s, 1.0) << what << " " << lane;  // (false for NaN)
    EXPECT_LE(r.peak_error_rad, bound) << what << " " << lane;
    // One unplanned safe state (this machine stalling on its own, see the
    // file comment) is tolerated and reported; more is a lane that does not
    // hold its ground.
    EXPECT_LE(r.later_safe_entries, 1) << what << " " << lane;
    EXPECT_LE(r.longest_rejected_run, 100u) << what << " " << lane;
  }

  // One group of lanes in real time, with `joint_extra` / `control_extra`
  // flags; `during` runs while they do (SIGSTOP from the test).
  void RunGroup(const std::vector<LaneDef>& lanes, const std::vector<std::string>& joint_extra,
                const std::vector<std::string>& control_extra, const std::string& what,
                double stall_end_s) {
    const std::string scenario = GroupScenario(lanes);
    for (const LaneDef& l : lanes) {
      Start("joint " + l.name, JointArgs(scenario, l.name, joint_extra));
      Start("control " + l.name, ControlArgs(scenario, l.name, control_extra));
    }
    ExpectAllFinish();
    for (const LaneDef& l : lanes) {
      ExpectRecovered(what, l.name, Measure(scenario, l.name, stall_end_s));
    }
  }
};

struct StallCase {
  const char* node;  // "joint" or "control"
  double stall_ms;
  std::size_t group;  // its lane group in CI (GroupsFor)
};

class RecoveryStall : public Recovery, public ::testing::WithParamInterface<StallCase> {};

// --inject-stall-ms on every lane's joint (or controller) at t = 8 s.
TEST_P(RecoveryStall, EveryLaneIsArmedAndTracksAgain) {
  STICTION_REQUIRE_REALTIME_HOST();
  const StallCase c = GetParam();
  const bool joint = std::string(c.node) == "joint";
  const std::vector<std::string> stall = Stall(c.stall_ms);
  // A stalled joint pauses its simulated time with it; a stalled controller
  // leaves the joint running (it goes to its safe state) for the stall.
  const double stall_end_s = joint ? kStallAtS : kStallAtS + c.stall_ms * 1e-3;
  const std::string what =
      std::string(c.node) + " stall " + std::to_string(int(c.stall_ms)) + " ms";
  for (const std::vector<LaneDef>& group : GroupsFor(c.group)) {
    const std::vector<LaneDef>* lanes = &group;
    RunGroup(*lanes, joint ? stall : std::vector<std::string>{},
             joint ? std::vector<std::string>{} : stall, what, stall_end_s);
    fs::remove_all(dir_ / "nodes");
  }
}

INSTANTIATE_TEST_SUITE_P(, RecoveryStall,
                         ::testing::Values(StallCase{"joint", 20, 0}, StallCase{"joint", 100, 1},
                                           StallCase{"joint", 500, 2}, StallCase{"control", 20, 1},
                                           StallCase{"control", 100, 2},
                                           StallCase{"control", 500, 0}),
                         [](const ::testing::TestParamInfo<StallCase>& param_info) {
                           return std::string(param_info.param.node) + "_" +
                                  std::to_string(static_cast<int>(param_info.param.stall_ms)) +
                                  "ms";
                         });

// SIGSTOP of each joint process for 100 ms, sent from this test at about
// t = 8 s of the run, then SIGCONT.
TEST_F(Recovery, JointStoppedBySignalFor100ms) {
  STICTION_REQUIRE_REALTIME_HOST();
  for (const std::vector<LaneDef>& group : GroupsFor(2)) {
    const std::vector<LaneDef>* lanes = &group;
    const std::string scenario = GroupScenario(*lanes);
    ASSERT_NO_FATAL_FAILURE(StartLanesAndWaitForTheStallTime(*lanes, scenario, {}));
    for (const LaneDef& l : *lanes) ASSERT_TRUE(group_.Signal("joint " + l.name, SIGSTOP));
    std::this_thread::sleep_for(milliseconds(100));
    for (const LaneDef& l : *lanes) ASSERT_TRUE(group_.Signal("joint " + l.name, SIGCONT));
    ExpectAllFinish();
    for (const LaneDef& l : *lanes) {
      // The stopped joint re-bases its schedule: its simulated time paused.
      const LaneRecovery r = Measure(scenario, l.name, kStallAtS + 1.0);
      ExpectRecovered("SIGSTOP 100 ms", l.name, r);
      EXPECT_NE(Log("joint " + l.name).find("behind schedule"), std::string::npos)
          << "the stop was not seen\n"
          << Log("joint " + l.name);
    }
    fs::remove_all(dir_ / "nodes");
  }
}

// The controller is killed at about t = 8 s and a new one started: the joint
// goes to its safe state, the new controller re-enters from where the joint
// is and tracks again by [12, 18] s.
TEST_F(Recovery, ControllerKilledAndRestartedMidRun) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::vector<LaneDef> lanes = {{"model", "model_lugre.yaml"},
                                      {"srwnn-tuned", "srwnn_tuned.yaml"}};
  const std::string scenario = GroupScenario(lanes);
  ASSERT_NO_FATAL_FAILURE(StartLanesAndWaitForTheStallTime(lanes, scenario, UdpOnly()));
  for (const LaneDef& l : lanes) {
    ASSERT_TRUE(group_.Signal("control " + l.name, SIGKILL));
    Start("control2 " + l.name, ControlArgs(scenario, l.name, UdpOnly()));
  }
  const auto status = WaitAll(seconds(static_cast<int>(kDurationS) + 40));
  for (const LaneDef& l : lanes) {
    EXPECT_EQ(status.at("joint " + l.name), 0) << Log("joint " + l.name);
    EXPECT_EQ(status.at("control2 " + l.name), 0) << Log("control2 " + l.name);
    EXPECT_NE(Log("joint " + l.name).find("SAFE STATE"), std::string::npos);
    // The new controller needs discovery (about 1–2 s) before it answers.
    const LaneRecovery r = Measure(scenario, l.name, kStallAtS);
    ExpectRecovered("controller restart", l.name, r);
  }
}

// The joint is killed at about t = 8 s and a new one started from cycle 0:
// the controller sees a new state writer, resets its compensator (counted as
// a restart, whatever it noticed of the loss) and the new run tracks as a
// fresh one does.
TEST_F(Recovery, JointKilledAndRestartedMidRun) {
  STICTION_REQUIRE_REALTIME_HOST();
  const std::vector<LaneDef> lanes = {{"model", "model_lugre.yaml"},
                                      {"srwnn-tuned", "srwnn_tuned.yaml"}};
  const std::string scenario = GroupScenario(lanes);
  ASSERT_NO_FATAL_FAILURE(StartLanesAndWaitForTheStallTime(lanes, scenario, UdpOnly()));
  for (const LaneDef& l : lanes) {
    ASSERT_TRUE(group_.Signal("joint " + l.name, SIGKILL));
  }
  fs::remove_all(dir_ / "nodes");  // (the killed joints wrote nothing)
  for (const LaneDef& l : lanes) Start("joint2 " + l.name, JointArgs(scenario, l.name, UdpOnly()));
  const auto status = WaitAll(seconds(static_cast<int>(kDurationS) + 50));
  for (const LaneDef& l : lanes) {
    EXPECT_EQ(status.at("joint2 " + l.name), 0) << Log("joint2 " + l.name);
    EXPECT_EQ(status.at("control " + l.name), 0) << Log("control " + l.name);
    EXPECT_NE(Log("control " + l.name).find("restarted 1 time(s)"), std::string::npos)
        << Log("control " + l.name);
    const LaneRecovery r = Measure(scenario, l.name, 0.0);
    ExpectRecovered("joint restart", l.name, r);
  }
}

// Processes whose command line names `domain` (the nodes compare started).
std::vector<std::string> ProcessesOnDomain(std::uint32_t domain) {
  std::vector<std::string> found;
  const std::string needle = std::string("--domain") + '\0' + std::to_string(domain) + '\0';
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "cmdline");
    const std::string cmdline((std::istreambuf_iterator<char>(in)), {});
    if (cmdline.find("stiction") != std::string::npos &&
        cmdline.find(needle) != std::string::npos) {
      found.push_back(name);
    }
  }
  return found;
}

// More real-time lanes than the cores hold (kLanes lanes, a joint and a
// controller process each, and a recorder on 2 cores): the joints notice they
// cannot keep the period, leave SCHED_FIFO, then stop; compare reports the
// overload and ends by itself within its timeout plus 10 s, with no process
// left behind. 6 lanes were not always enough: in session 8's second
// clean-clone CI run all 6 pairs kept their period on a quick host (no
// overload, exit 0, the recorder saw 239–1026 of 18001 states of each lane).
constexpr int kOverloadLanes = 12;
TEST_F(Recovery, OverloadedRunEndsByItselfAndSaysSo) {
  std::string lanes;
  for (int i = 0; i < kOverloadLanes; ++i)
    lanes += Lane("pd" + std::to_string(i), "pd_robust.yaml");
  const std::vector<LaneDef> names = {{"overload", ""}};
  const std::string scenario = ScenarioAt(names, lanes);
  constexpr int kTimeoutS = 40;
  const auto start = std::chrono::steady_clock::now();
  // The old layout, a joint and a controller process per lane (12 processes
  // and a recorder on 2 cores), is what overloads this machine; one process
  // per side carries the same 6 lanes (MultiLane tests, README).
  Start("compare", {"compare", "--scenario", scenario, "--transport", "dds-realtime", "--domain",
                    std::to_string(domain_), "--allow-overcommit", "--lanes-per-process", "1",
                    "--timeout", std::to_string(kTimeoutS), "--out", (dir_ / "out").string()});
  const int status = WaitFor("compare", seconds(kTimeoutS + 10));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[ measured ] overloaded run (%d lanes + recorder, 2 cores): ended after %.1f s, "
      "exit %d\n",
      kOverloadLanes, wall_s, status);
  EXPECT_NE(status, -1) << "compare still running after its timeout + 10 s";
  EXPECT_EQ(status, 1) << Log("compare");
  EXPECT_NE(Log("compare").find("overload"), std::string::npos) << Log("compare");
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_TRUE(ProcessesOnDomain(domain_).empty())
      << "left behind: " << ProcessesOnDomain(domain_).size();
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report.json")) << "no report passed off as complete";
}

// A run that obviously cannot fit is refused before anything starts.
TEST_F(Recovery, RealtimeRunThatCannotFitIsRefusedInOneLine) {
  std::string lanes;
  for (int i = 0; i < 64; ++i) lanes += Lane("pd" + std::to_string(i), "pd_robust.yaml");
  const std::string scenario = ScenarioAt({{"sixty-four", ""}}, lanes);
  Start("compare", {"compare", "--scenario", scenario, "--transport", "dds-realtime", "--domain",
                    std::to_string(domain_), "--out", (dir_ / "out").string()});
  EXPECT_EQ(WaitFor("compare", seconds(20)), 2);
  std::string log = Log("compare");
  EXPECT_NE(log.find("stiction: error: dds-realtime: 64 lanes cannot keep a 1.000 ms period on "),
            std::string::npos)
      << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "logs")) << "nothing is started";
  // A pair of processes per lane costs far more: 16 lanes are refused then.
  std::string sixteen;
  for (int i = 0; i < 16; ++i) sixteen += Lane("pd" + std::to_string(i), "pd_robust.yaml");
  const std::string scenario16 = ScenarioAt({{"sixteen", ""}}, sixteen);
  Start("compare16",
        {"compare", "--scenario", scenario16, "--transport", "dds-realtime", "--lanes-per-process",
         "1", "--domain", std::to_string(domain_), "--out", (dir_ / "out16").string()});
  EXPECT_EQ(WaitFor("compare16", seconds(20)), 2);
  log = Log("compare16");
  EXPECT_NE(log.find("stiction: error: dds-realtime: 16 lanes cannot keep a 1.000 ms period on "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("with a pair of processes per lane"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir_ / "out16" / "logs")) << "nothing is started";
}

}  // namespace
}  // namespace stiction
