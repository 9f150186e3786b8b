// What the integration tests of the DDS nodes share: a fixture that writes a
// short scenario, starts real `stiction` processes (ProcessGroup, stopped in
// TearDown) on a pid-based domain id and topic suffix, and bounded waits; and
// a probe that reads a joint's state topic from the test process.
#pragma once

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <stiction/wire/stictionPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "stiction/cli/process_group.h"
#include "stiction/dds/lane_topics.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/test_ids.h"

namespace stiction::nodetest {

inline const std::string kBinary = STICTION_BINARY;
inline const std::string kConfig = STICTION_CONFIG_DIR;

class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("stiction_nodes_" + std::to_string(getpid()) + "_" + info->test_suite_name() + "_" +
            info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    domain_ = dds::PidBasedDomainId(7);
    suffix_ = dds::PidTopicSuffix();
  }
  void TearDown() override { group_.StopAll(); }

  // A short copy of the paper scenario with absolute paths; `extra` is more
  // top-level YAML (load, encoder, ...).
  std::string Scenario(double duration_s, const std::string& lanes, const std::string& extra = "") {
    std::ostringstream y;
    y << "name: nodes-test\nservo_period_s: 0.001\nduration_s: " << duration_s
      << "\nsteady_state_from_s: 0.5\nseed: 3\njoint: " << kConfig
      << "/joints/nominal.yaml\n"
         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\n"
      << extra << "lanes:\n"
      << lanes;
    const std::string path = (dir_ / "scenario.yaml").string();
    std::ofstream(path) << y.str();
    return path;
  }
  static std::string Lane(const std::string& name, const std::string& file) {
    return "  - name: " + name + "\n    compensator: " + kConfig + "/compensators/" + file + "\n";
  }

  // `stiction <args>` with the lane's --config, --lane, --domain and --topic-suffix.
  std::vector<std::string> LaneArgs(const std::string& scenario, const std::string& lane) const {
    return {"--config",       scenario, "--lane", lane, "--domain", std::to_string(domain_),
            "--topic-suffix", suffix_};
  }

  std::vector<std::string> Node(std::vector<std::string> args) {
    std::vector<std::string> all = {kBinary, "--log-level", "info"};
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }

  // Starts `stiction <args>` as `name`, output to DIR/<name>.log.
  void Start(const std::string& name, const std::vector<std::string>& args) {
    group_.Start(name, Node(args), (dir_ / (name + ".log")).string());
  }

  // Waits (bounded) for every started process to exit; returns name → status.
  std::map<std::string, int> WaitAll(std::chrono::seconds bound) {
    std::map<std::string, int> status = group_.WaitAll(bound);
    EXPECT_EQ(group_.running(), 0u) << "processes still running after the bound";
    return status;
  }

  // Waits (bounded) for one process to exit; returns its status, -1 if it did not.
  int WaitFor(const std::string& name, std::chrono::seconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < deadline) {
      for (const cli::ProcessGroup::Exit& e : group_.Poll()) {
        exits_[e.name] = e.status;
      }
      if (exits_.count(name)) return exits_[name];
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  // Waits (bounded) until `name`'s log contains `text`.
  bool WaitForLog(const std::string& name, const std::string& text,
                  std::chrono::milliseconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < deadline) {
      if (Log(name).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  std::string Log(const std::string& name) {
    std::ifstream in(dir_ / (name + ".log"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  int RunCommand(const std::vector<std::string>& args, const std::string& name,
                 std::chrono::seconds bound) {
    Start(name, args);
    auto status = WaitAll(bound);
    return status.count(name) ? status[name] : -1;
  }

  std::filesystem::path dir_;
  std::uint32_t domain_{0};
  std::string suffix_;
  cli::ProcessGroup group_;
  std::map<std::string, int> exits_;  // reaped by WaitFor
};

// Reads the joint's state topic from the test process (a reader of the
// control_loop profile: call dds::LoadQosProfiles on control_loop.xml first).
class StateProbe {
 public:
  StateProbe(std::uint32_t domain, const std::string& lane, const std::string& suffix)
      : log_(std::make_shared<spdlog::logger>("probe",
                                              std::make_shared<spdlog::sinks::null_sink_mt>())),
        participant_({domain, "control_loop_participant", ""}, log_),
        reader_(participant_, dds::LaneTopicsFor(lane, suffix).joint_state,
                {"control_loop_reader", dds::ReceiveMode::kLatestBox, {}, {}, {}}) {}
  bool Latest(wire::JointState& s) { return reader_.latest().Get(s); }
  dds::Participant& participant() { return participant_; }

 private:
  std::shared_ptr<spdlog::logger> log_;
  dds::Participant participant_;
  dds::Reader<wire::JointStatePubSubType> reader_;
};

// Polls the probe every millisecond until `done(state)` or the bound.
template <typename Predicate>
bool WaitForState(StateProbe& probe, wire::JointState& s, std::chrono::milliseconds bound,
                  Predicate done) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  while (std::chrono::steady_clock::now() < deadline) {
    if (probe.Latest(s) && done(s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace stiction::nodetest
