// Multi-lane joint and controller processes (issue 15): one joint process for
// several joints, one controller process for several compensators, and the
// mixed layouts a user splits across hosts.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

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

class MultiLane : public nodetest::NodeTest {
 protected:
  std::vector<std::string> Common(const std::string& scenario) const {
    return {"--config", scenario, "--domain", std::to_string(domain_), "--topic-suffix", suffix_};
  }
  std::vector<std::string> With(std::vector<std::string> head,
                                const std::vector<std::string>& tail) const {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  }
  // Real time as compare runs it (SCHED_FIFO 50 when root), on UDP only:
  // with the shared-memory transport Fast DDS 2.9.1 can abort a process whose
  // killed peer held one of its shared-memory mutexes (README "Faults").
  static std::vector<std::string> Priority(std::vector<std::string> args) {
    if (geteuid() == 0) args.insert(args.end(), {"--rt-priority", "50"});
    args.insert(args.end(), {"--qos", kConfig + "/qos/udp_only.xml", "--profile", "udp_only"});
    return args;
  }
};

// Every column of two node records equal, except the wall-clock ones.
void ExpectSameRecord(const fs::path& a, const fs::path& b) {
  SCOPED_TRACE(a.filename().string());
  const io::CsvTable x = io::ReadCsvTable(a.string());
  const io::CsvTable y = io::ReadCsvTable(b.string());
  ASSERT_EQ(x.columns, y.columns);
  ASSERT_EQ(x.rows.size(), y.rows.size());
  ASSERT_GT(x.rows.size(), 0u);
  std::size_t compared = 0;
  for (std::size_t c = 0; c < x.columns.size(); ++c) {
    const std::string& name = x.columns[c];
    if (name == "source_stamp_ns" || name == "compute_time_ns") continue;
    for (std::size_t r = 0; r < x.rows.size(); ++r) {
      const double u = x.rows[r][c];
      const double v = y.rows[r][c];
      ASSERT_TRUE(u == v || (std::isnan(u) && std::isnan(v))) << name << " row " << r;
    }
    ++compared;
  }
  EXPECT_GE(compared, 3u);
}

// Lockstep, in two layouts: compare's default (one joint process and one
// controller process for the three lanes) and a mixed one (one 3-lane joint
// process, three single-lane controller processes). Every lane's records are
// the same sample for sample (and the default layout equals the in-process
// run: Nodes.LockstepOverDdsEqualsInProcess).
TEST_F(MultiLane, LockstepMixedLayoutEqualsOneProcessPerSide) {
  const std::string scenario =
      Scenario(2.0, Lane("pd", "pd.yaml") + Lane("srwnn", "srwnn_paper.yaml") +
                        Lane("tuned", "srwnn_tuned.yaml"));
  const fs::path joined = dir_ / "joined";
  ASSERT_EQ(RunCommand({"compare", "--scenario", scenario, "--out", joined.string(), "--transport",
                        "dds-lockstep", "--no-recorder", "--domain", std::to_string(domain_),
                        "--timeout", "120"},
                       "joined", std::chrono::seconds(150)),
            0)
      << Log("joined");
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(joined / "report.json"));
  EXPECT_EQ(report.at("processes"), 2) << "one joint and one controller process, no recorder";

  const fs::path mixed = dir_ / "mixed";
  const std::vector<std::string> common = Common(scenario);
  Start("joint", With({"joint", "--lanes", "all", "--mode", "lockstep", "--record", mixed.string()},
                      common));
  for (const std::string lane : {"pd", "srwnn", "tuned"}) {
    Start("control_" + lane, With({"control", "--lane", lane, "--mode", "lockstep", "--idle-exit",
                                   "10", "--record", mixed.string()},
                                  common));
  }
  auto status = WaitAll(std::chrono::seconds(120));
  ASSERT_EQ(status["joint"], 0) << Log("joint");
  for (const std::string lane : {"pd", "srwnn", "tuned"}) {
    EXPECT_EQ(status["control_" + lane], 0) << Log("control_" + lane);
    for (const std::string kind : {".joint_state.csv", ".torque_command.csv", ".diagnostics.csv"}) {
      ExpectSameRecord(joined / "nodes" / (lane + kind), mixed / (lane + kind));
    }
  }
  EXPECT_NE(Log("joint").find("3 lanes (pd, srwnn, tuned): peers matched, running"),
            std::string::npos);
}

// Real time, a 3-lane joint process with one controller process per lane:
// killing lane b's controller puts lane b, and only lane b, in its safe
// state; lanes a and c go on being answered.
TEST_F(MultiLane, KilledControllerOfOneLaneSafeStatesOnlyThatLane) {
  STICTION_REQUIRE_REALTIME_HOST();
  dds::LoadQosProfiles(kConfig + "/qos/control_loop.xml");
  // pd_robust: the paper gains sit at the discrete stability edge and a late
  // command on a loaded machine makes them oscillate (see pd_robust.yaml).
  const std::string scenario =
      Scenario(30.0, Lane("a", "pd_robust.yaml") + Lane("b", "pd_robust.yaml") +
                         Lane("c", "pd_robust.yaml"));
  const std::string stats = (dir_ / "stats.json").string();
  const std::vector<std::string> common = Common(scenario);
  StateProbe probe_a(domain_, "a", suffix_);
  StateProbe probe_b(domain_, "b", suffix_);
  StateProbe probe_c(domain_, "c", suffix_);
  Start("joint", Priority(With({"joint", "--lanes", "a,b,c", "--mode", "realtime",
                                "--state-readers", "2", "--stats", stats},
                               common)));
  for (const std::string lane : {"a", "b", "c"}) {
    Start("control_" + lane,
          Priority(With({"control", "--lane", lane, "--mode", "realtime"}, common)));
  }
  const auto armed = [](const wire::JointState& x) {
    return x.sequence() > 1000 && (x.fault_flags() & wire::kFaultSafeState) == 0;
  };
  wire::JointState a;
  wire::JointState b;
  wire::JointState c;
  ASSERT_TRUE(WaitForState(probe_b, b, std::chrono::seconds(30), armed)) << Log("joint");
  ASSERT_TRUE(WaitForState(probe_a, a, std::chrono::seconds(5), armed)) << Log("joint");
  ASSERT_TRUE(WaitForState(probe_c, c, std::chrono::seconds(5), armed)) << Log("joint");

  // What lanes a and c had applied when b's controller died.
  ASSERT_TRUE(probe_a.Latest(a));
  ASSERT_TRUE(probe_c.Latest(c));
  const wire::JointState a_at_kill = a;
  const wire::JointState c_at_kill = c;
  ASSERT_TRUE(group_.Signal("control_b", SIGKILL));
  ASSERT_TRUE(WaitForState(probe_b, b, std::chrono::seconds(10), [](const wire::JointState& x) {
    return (x.fault_flags() & wire::kFaultSafeState) != 0;
  })) << Log("joint");
  const std::uint64_t killed_at = b.sequence();
  // Two more seconds of the others.
  ASSERT_TRUE(WaitForState(probe_a, a, std::chrono::seconds(10), [&](const wire::JointState& x) {
    return x.sequence() > killed_at + 2000;
  }));
  ASSERT_TRUE(probe_c.Latest(c));
  ASSERT_TRUE(probe_b.Latest(b));
  EXPECT_NE(b.fault_flags() & wire::kFaultSafeState, 0u);
  EXPECT_EQ(b.applied_torque_nm(), 0.0) << "lane b applies zero torque";
  EXPECT_EQ(a.fault_flags() & wire::kFaultSafeState, 0u) << "lane a keeps running";
  EXPECT_EQ(c.fault_flags() & wire::kFaultSafeState, 0u) << "lane c keeps running";
  // After the kill, a and c are answered nearly every cycle: b's dead
  // controller costs them nothing. The bound is measured: see the
  // [ measured ] line (a loaded 2-core machine still misses the odd cycle).
  for (const auto& [name, before, after] :
       {std::tuple<const char*, wire::JointState, wire::JointState>{"a", a_at_kill, a},
        std::tuple<const char*, wire::JointState, wire::JointState>{"c", c_at_kill, c}}) {
    const double cycles = static_cast<double>(after.sequence() - before.sequence());
    const double applied =
        static_cast<double>(after.applied_commands() - before.applied_commands());
    std::printf(
        "[ measured ] lane %s after b's controller died: %.0f of %.0f commands applied "
        "(%.2f %%)\n",
        name, applied, cycles, 100.0 * applied / cycles);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    // Instrumented builds run 5–15× slower: the fraction is reported, the
    // safe-state facts above and below are what is checked there.
    (void)applied;
#else
    EXPECT_GE(applied, 0.98 * cycles) << name;
#endif
  }

  ASSERT_TRUE(group_.Signal("joint", SIGTERM));
  ASSERT_EQ(WaitFor("joint", std::chrono::seconds(20)), 0) << Log("joint");
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  ASSERT_EQ(j.at("lanes").size(), 3u);
  for (const nlohmann::json& lane : j.at("lanes")) {
    const std::string name = lane.at("lane");
    SCOPED_TRACE(name);
    const auto cycles = lane.at("cycles").get<std::uint64_t>();
    const auto applied = lane.at("applied_commands").get<std::uint64_t>();
    const auto missing = lane.at("missing_commands").get<std::uint64_t>();
    std::printf(
        "[ measured ] lane %s: %llu cycles, %llu applied, %llu missing, %llu late, "
        "safe-state entries %llu (process late wake-ups %llu)\n",
        name.c_str(), static_cast<unsigned long long>(cycles),
        static_cast<unsigned long long>(applied), static_cast<unsigned long long>(missing),
        static_cast<unsigned long long>(lane.at("late_commands").get<std::uint64_t>()),
        static_cast<unsigned long long>(lane.at("safe_state_entries").get<std::uint64_t>()),
        static_cast<unsigned long long>(j.at("late_cycles").get<std::uint64_t>()));
    if (name == "b") {
      EXPECT_EQ(lane.at("safe_state_entries"), 1);
      EXPECT_LT(applied, cycles - 1000) << "nothing applied after its controller died";
    } else {
      EXPECT_EQ(lane.at("safe_state_entries"), 0);
    }
  }
}

}  // namespace
}  // namespace stiction
