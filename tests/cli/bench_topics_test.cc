// `stiction bench topics` (issue 15): per-lane topics, one keyed topic per
// kind and the per-lane control without data-sharing, each run as a joint and
// a controller process on its own domain and topic suffix; the test checks
// that every layout ran every cycle and that the outputs say so, not how fast
// (timing belongs to the benchmark itself). Labelled integration.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.h"
#include "stiction/bench_wire/keyed_lanes.h"
#include "stiction/dds/test_ids.h"
#include "stiction/wire/stiction.h"

namespace stiction::cli {
namespace {

namespace fs = std::filesystem;
using test_support::ReadFile;
using test_support::RunProgram;

class BenchTopics : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stiction_bench_topics_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Args(std::vector<std::string> extra) const {
    // Bounded everywhere: each run (--timeout), and the whole command below.
    std::vector<std::string> args = {"bench",          "topics",
                                     "--out",          (dir_ / "out").string(),
                                     "--lanes",        "4",
                                     "--cycles",       "60",
                                     "--warmup",       "10",
                                     "--repetitions",  "1",
                                     "--rt-priority",  "0",
                                     "--timeout",      "40",
                                     "--domain",       std::to_string(dds::PidBasedDomainId(17)),
                                     "--topic-suffix", dds::PidTopicSuffix()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  fs::path dir_;
};

TEST_F(BenchTopics, RunsEveryLayoutToTheLastCycleAndWritesItsOutputs) {
  const auto run = RunProgram(STICTION_BINARY, dir_, Args({}), 150);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "out" / "topics.json"));
  ASSERT_EQ(j.at("runs").size(), 3u);
  const std::vector<std::string> order = {"per-lane", "keyed", "per-lane-no-data-sharing"};
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& r = j.at("runs")[i];
    EXPECT_EQ(r.at("layout"), order[i]) << "interleaved in this order";
    const nlohmann::json& joint = r.at("joint");
    EXPECT_EQ(joint.at("cycles"), 60);
    EXPECT_EQ(joint.at("state_topics"), order[i] == "keyed" ? 1 : 4);
    EXPECT_EQ(joint.at("command_topics"), order[i] == "keyed" ? 1 : 4);
    // Every lane's every state (warm-up included) was answered at least once.
    EXPECT_GE(r.at("controller").at("answered").get<int>(), 4 * 70);
    EXPECT_GT(r.at("discovery_ms").get<double>(), 0.0);
    EXPECT_GE(r.at("discovery_ms").get<double>(), joint.at("discovery_ms").get<double>());
    EXPECT_GT(r.at("cpu_joint_s").get<double>(), 0.0);
    EXPECT_GT(r.at("round_trip_median_us").get<double>(), 0.0);
    EXPECT_LE(r.at("round_trip_median_us").get<double>(), r.at("round_trip_p99_us").get<double>());
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "runs" / ("1-" + order[i]) / "joint.log"));
  }
  // One repetition: the medians are that run's figures, the ratio theirs.
  EXPECT_DOUBLE_EQ(j.at("ratio_keyed_over_per_lane").at("round_trip_median_us").get<double>(),
                   j.at("runs")[1].at("round_trip_median_us").get<double>() /
                       j.at("runs")[0].at("round_trip_median_us").get<double>());
  const std::string md = ReadFile(dir_ / "out" / "topics.md");
  EXPECT_NE(md.find("| cycle round trip, p99 [µs] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | keyed |"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "topics.dat"));
  EXPECT_NE(run.out.find("bench topics (4 lanes, 60 cycles, median of 1): discovery "),
            std::string::npos)
      << run.out;
}

TEST_F(BenchTopics, AMissingQosFileFailsBeforeAnythingStarts) {
  const auto run = RunProgram(STICTION_BINARY, dir_, Args({"--qos", "/nonexistent/qos.xml"}), 30);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("/nonexistent/qos.xml"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "runs"));
}

// The keyed variants carry the nodes' wire types field for field; only the
// key differs.
TEST(BenchTopicsTypes, KeyedVariantsHaveTheLayoutOfTheNodeTypes) {
  EXPECT_EQ(sizeof(bench_wire::KeyedJointState), sizeof(wire::JointState));
  EXPECT_EQ(sizeof(bench_wire::KeyedTorqueCommand), sizeof(wire::TorqueCommand));
  EXPECT_EQ(bench_wire::KeyedJointState::getMaxCdrSerializedSize(),
            wire::JointState::getMaxCdrSerializedSize());
  EXPECT_EQ(bench_wire::KeyedTorqueCommand::getMaxCdrSerializedSize(),
            wire::TorqueCommand::getMaxCdrSerializedSize());
  EXPECT_TRUE(bench_wire::KeyedJointState::isKeyDefined());
  EXPECT_TRUE(bench_wire::KeyedTorqueCommand::isKeyDefined());
  EXPECT_FALSE(wire::JointState::isKeyDefined());
}

}  // namespace
}  // namespace stiction::cli
