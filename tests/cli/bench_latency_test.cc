// `stiction bench latency --reference ddsperf`: the lockstep loop and Cyclone's
// ddsperf ping/pong in one run, both figures and their ratio in latency.json;
// without ddsperf, stiction's own figures and the reason. Real processes on
// their own domains (labelled integration).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace stiction::cli {
namespace {

namespace fs = std::filesystem;
using test_support::ReadFile;
using test_support::RunProgram;

class BenchLatency : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stiction_bench_latency_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Args(std::vector<std::string> extra) const {
    std::vector<std::string> args = {
        "bench",      "latency", "--out",    (dir_ / "out").string(),
        "--duration", "2",       "--domain", std::to_string(20 + getpid() % 100 * 2)};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  nlohmann::json Latency() const {
    return nlohmann::json::parse(ReadFile(dir_ / "out" / "latency.json"));
  }
  fs::path dir_;
};

TEST_F(BenchLatency, ReferenceDdsperfRunsInTheSameRunAndGivesTheRatio) {
  const auto run =
      RunProgram(STICTION_BINARY, dir_, Args({"--reference", "ddsperf", "--rounds", "2"}), 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = Latency();
  ASSERT_EQ(j.at("rounds").size(), 2u);
  for (const nlohmann::json& round : j.at("rounds")) {
    EXPECT_GT(round.at("median_us").get<double>(), 0.0);
    EXPECT_GT(round.at("reference_median_us").get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(
        round.at("ratio").get<double>(),
        round.at("median_us").get<double>() / round.at("reference_median_us").get<double>());
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "round-1" / "ddsperf_ping.log"));
  }
  // Two rounds: the medians are the means of the two.
  const double r0 = j.at("rounds")[0].at("ratio").get<double>();
  const double r1 = j.at("rounds")[1].at("ratio").get<double>();
  EXPECT_DOUBLE_EQ(j.at("ratio").get<double>(), 0.5 * (r0 + r1));
  EXPECT_GT(j.at("reference_p99_us").get<double>(), 0.0);
  EXPECT_NE(run.out.find("ddsperf ping/pong (64 B, reliable): median "), std::string::npos)
      << run.out;
}

TEST_F(BenchLatency, WithoutDdsperfItSaysSoAndStillWritesItsOwnFigures) {
  const auto run = RunProgram(
      STICTION_BINARY, dir_,
      Args({"--reference", "ddsperf", "--rounds", "1", "--ddsperf", "/nonexistent/ddsperf"}), 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("/nonexistent/ddsperf not found (Debian package cyclonedds-tools)"),
            std::string::npos)
      << run.err;
  const nlohmann::json j = Latency();
  EXPECT_GT(j.at("median_us").get<double>(), 0.0);
  EXPECT_TRUE(j.at("reference_median_us").is_null());
  EXPECT_TRUE(j.at("ratio").is_null());
  EXPECT_NE(j.at("reference_problem").get<std::string>().find("not found"), std::string::npos);
}

// `--reference fastdds`: the bare Fast DDS ping/pong (64 B and 224 B) on the
// loop's profiles, in the same run; every figure positive and finite, the
// ratio stiction's median over it, and its processes gone when the run ends.
TEST_F(BenchLatency, ReferenceFastDdsRunsABarePingPongOnTheSameProfiles) {
  const auto run =
      RunProgram(STICTION_BINARY, dir_, Args({"--reference", "fastdds", "--rounds", "1"}), 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = Latency();
  for (const std::string key : {"fastdds_median_us", "fastdds_p99_us", "ratio_to_fastdds",
                                "fastdds_224_median_us", "ratio_to_fastdds_224"}) {
    SCOPED_TRACE(key);
    ASSERT_TRUE(j.at(key).is_number()) << j.dump(2);
    EXPECT_GT(j.at(key).get<double>(), 0.0);
    EXPECT_TRUE(std::isfinite(j.at(key).get<double>()));
  }
  EXPECT_LE(j.at("fastdds_median_us").get<double>(), j.at("fastdds_p99_us").get<double>());
  const nlohmann::json& round = j.at("rounds")[0];
  EXPECT_DOUBLE_EQ(
      round.at("ratio_to_fastdds").get<double>(),
      round.at("median_us").get<double>() / round.at("fastdds_median_us").get<double>());
  EXPECT_EQ(round.at("fastdds_round_trips").get<long long>(), 2000);  // 2 s of 1 ms cycles
  EXPECT_FALSE(j.contains("reference_median_us")) << "no ddsperf asked for";
  EXPECT_NE(run.out.find("bare Fast DDS ping/pong (64 B, reliable, control_loop): median "),
            std::string::npos)
      << run.out;
  // Both peers exited: no process with this test's directory in its arguments is left.
  const auto left =
      RunProgram("/usr/bin/pgrep", dir_, {"-f", "[p]ing-pong-peer.*" + dir_.string()}, 10);
  EXPECT_NE(left.exit_code, 0) << left.out;
}

// The breakdown of the round trip (the nodes' --timing stamps joined by
// sequence number): every segment is there, none is negative, and together
// they are the round trip.
TEST_F(BenchLatency, BreaksTheRoundTripIntoSegmentsThatSumToIt) {
  const auto run = RunProgram(STICTION_BINARY, dir_, Args({"--rounds", "1"}), 120);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = Latency();
  const std::vector<std::string> names = {
      "plant_step",       "state_fill",       "state_delivery", "controller_entry",
      "compensator_step", "command_delivery", "joint_gate"};
  ASSERT_EQ(j.at("segments").size(), names.size()) << j.at("segments").dump();
  double sum_of_means = 0.0;
  double sum_of_medians = 0.0;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const nlohmann::json& s = j.at("segments").at(name);
    EXPECT_GE(s.at("min_us").get<double>(), 0.0) << "stamps of one monotonic clock";
    EXPECT_LE(s.at("median_us").get<double>(), s.at("p99_us").get<double>());
    sum_of_means += s.at("mean_us").get<double>();
    sum_of_medians += s.at("median_us").get<double>();
    EXPECT_TRUE(j.at("rounds")[0].at("segments").contains(name));
  }
  const nlohmann::json& rt = j.at("segments_round_trip");
  // 2 s of 1 ms cycles, cycle 0 left out.
  EXPECT_GE(j.at("cycles").get<double>(), 2000.0);
  // The parts partition each cycle's round trip: the means add up exactly.
  EXPECT_NEAR(sum_of_means, rt.at("mean_us").get<double>(), 1e-6 * rt.at("mean_us").get<double>());
  // Medians do not add, but the sum of the parts' medians is near the whole's,
  // and the joined round trip is the one the joint measures itself.
  EXPECT_GT(sum_of_medians, 0.5 * rt.at("median_us").get<double>());
  EXPECT_LT(sum_of_medians, 1.5 * rt.at("median_us").get<double>());
  EXPECT_NEAR(rt.at("median_us").get<double>(), j.at("median_us").get<double>(),
              0.1 * j.at("median_us").get<double>());
  EXPECT_GT(j.at("write_calls").at("state_write_call").at("median_us").get<double>(), 0.0);
  EXPECT_NE(run.out.find("round trip in parts ("), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("  state delivery "), std::string::npos) << run.out;
}

}  // namespace
}  // namespace stiction::cli

namespace stiction::cli {
namespace {

// `stiction bench wakeup`: the machine's timer baseline, as JSON and one line.
TEST(BenchWakeup, CountsEveryPeriodAndWritesItsFigures) {
  const fs::path dir =
      fs::temp_directory_path() / ("stiction_bench_wakeup_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const test_support::RunResult r =
      RunProgram(STICTION_BINARY, dir,
                 {"bench", "wakeup", "--duration", "0.5", "--period-ms", "2", "--out",
                  (dir / "wakeup.json").string()},
                 30);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "wakeup.json"));
  EXPECT_EQ(j.at("periods"), 250);
  EXPECT_EQ(j.at("period_ms"), 2.0);
  const double median = j.at("median_lateness_us").get<double>();
  const double p99 = j.at("p99_lateness_us").get<double>();
  const double max = j.at("max_lateness_us").get<double>();
  EXPECT_GE(median, 0.0) << "an absolute sleep never returns early";
  EXPECT_LE(median, p99);
  EXPECT_LE(p99, max);
  EXPECT_LE(j.at("late_wakeups").get<int>(), 250);
  EXPECT_NE(r.out.find("bench wakeup: 250 periods of 2.000 ms"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stiction::cli
