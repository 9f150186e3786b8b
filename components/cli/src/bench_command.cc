// `stiction bench latency`: a lockstep loop between a joint and a PD
// controller, two processes on the control-loop profile, for a bounded time.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "stiction/cli/node_options.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"

namespace stiction::cli {

namespace {

struct LatencyOptions {
  std::string out_dir{"out/bench"};
  std::string scenario;
  std::string qos_file;
  std::string profile{"control_loop"};
  std::string control_profile;  // empty: `profile` (per-role profiles: secure.xml)
  std::string joint_netns;      // run the joint in this network namespace ("": here)
  std::string control_netns;    // run the controller in this network namespace
  double duration_s{10.0};
  std::uint32_t domain_id{0};
  double timeout_s{120.0};
  int rt_priority{-1};  // -1: SCHED_FIFO 50 when run as root, else none
};

int RunLatency(const LatencyOptions& o, spdlog::logger& log) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + o.out_dir + "': " + ec.message());
  const std::string self = SelfExecutable();
  const std::string stats = o.out_dir + "/joint_stats.json";
  const std::string suffix = "_bench_" + std::to_string(getpid());
  std::vector<std::string> common = {"--config",       o.scenario,
                                     "--lane",         "pd",
                                     "--domain",       std::to_string(o.domain_id),
                                     "--topic-suffix", suffix,
                                     "--qos",          o.qos_file,
                                     "--duration",     std::to_string(o.duration_s)};
  const int priority = o.rt_priority >= 0 ? o.rt_priority : (geteuid() == 0 ? 50 : 0);
  if (priority > 0) {
    common.push_back("--rt-priority");
    common.push_back(std::to_string(priority));
  }
  const std::string control_profile = o.control_profile.empty() ? o.profile : o.control_profile;
  const auto with = [&](std::vector<std::string> head, const std::string& profile) {
    std::vector<std::string> all = {self, "--log-level", "warn"};
    all.insert(all.end(), head.begin(), head.end());
    all.insert(all.end(), common.begin(), common.end());
    all.push_back("--profile");
    all.push_back(profile);
    return all;
  };
  ProcessGroup group;
  group.Start(
      "joint",
      InNetworkNamespace(o.joint_netns,
                         with({"joint", "--mode", "lockstep", "--stats", stats}, o.profile)),
      o.out_dir + "/joint.log");
  group.Start("control",
              InNetworkNamespace(
                  o.control_netns,
                  with({"control", "--mode", "lockstep", "--idle-exit", "10"}, control_profile)),
              o.out_dir + "/control.log");
  log.info(
      "bench latency: lockstep joint + pd controller, {} s simulated, profiles {} / {} ({}), "
      "SCHED_FIFO {}",
      o.duration_s, o.profile, control_profile, o.qos_file, priority);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  while (group.running() > 0) {
    for (const ProcessGroup::Exit& e : group.Poll()) {
      if (e.status != 0) {
        group.StopAll();
        throw std::runtime_error(e.name + " failed (exit " + std::to_string(e.status) +
                                 "): " + LastLogLine(e.log_path));
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      group.StopAll();
      throw std::runtime_error("bench latency did not finish within " +
                               std::to_string(o.timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json result = {{"median_us", j.at("round_trip_median_us")},
                                 {"p99_us", j.at("round_trip_p99_us")},
                                 {"max_us", j.at("round_trip_max_us")},
                                 {"rate_hz", j.at("rate_hz")},
                                 {"cycles", j.at("cycles")},
                                 {"profile", o.profile},
                                 {"control_profile", control_profile},
                                 {"joint_netns", o.joint_netns},
                                 {"control_netns", o.control_netns},
                                 {"sched_fifo_priority", priority},
                                 {"qos_file", o.qos_file},
                                 {"what",
                                  "state write -> answering command taken, in the joint; "
                                  "lockstep, joint and pd controller in two processes"}};
  WriteFileAtomically(o.out_dir + "/latency.json", result.dump(2) + "\n");
  std::printf(
      "lockstep round trip: median %.1f us, p99 %.1f us, max %.1f us; %.0f cycles/s "
      "(%llu cycles) -> %s/latency.json\n",
      j.at("round_trip_median_us").get<double>(), j.at("round_trip_p99_us").get<double>(),
      j.at("round_trip_max_us").get<double>(), j.at("rate_hz").get<double>(),
      j.at("cycles").get<unsigned long long>(), o.out_dir.c_str());
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace

void AddBenchCommand(CLI::App& app, SubcommandList& list) {
  CLI::App* bench = app.add_subcommand("bench",
                                       "Benchmarks of the DDS loop.\n"
                                       "Example:\n"
                                       "  stiction bench latency --out out/bench --duration 10");
  bench->require_subcommand(1);
  auto o = std::make_shared<LatencyOptions>();
  o->scenario = DefaultConfigDir() + "/scenarios/paper.yaml";
  o->qos_file = DefaultConfigDir() + "/qos/control_loop.xml";
  CLI::App* latency = bench->add_subcommand(
      "latency",
      "Lockstep state->command round trip between two processes on the control-loop\n"
      "profile; writes DIR/latency.json (median_us, p99_us, max_us, rate_hz).\n"
      "Example:\n"
      "  stiction bench latency --out out/bench --duration 10\n"
      "  stiction bench latency --qos out/security/secure.xml --profile secure_joint \\\n"
      "      --control-profile secure_controller");
  latency->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  latency->add_option("--duration", o->duration_s, "simulated seconds (1 kHz cycles)")
      ->check(PositiveNumber())
      ->capture_default_str();
  latency->add_option("--domain", o->domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  latency->add_option("--qos", o->qos_file, "Fast DDS XML profile file")->capture_default_str();
  latency->add_option("--profile", o->profile, "profile NAME (the joint's, and the controller's)")
      ->capture_default_str();
  latency->add_option("--control-profile", o->control_profile,
                      "the controller's profile NAME if it differs (e.g. secure_controller)");
  latency->add_option("--joint-netns", o->joint_netns,
                      "run the joint in this network namespace (ip netns exec; root)");
  latency->add_option("--control-netns", o->control_netns,
                      "run the controller in this network namespace (ip netns exec; root)");
  latency
      ->add_option("--rt-priority", o->rt_priority,
                   "SCHED_FIFO priority of both nodes (0: none; default 50 as root)")
      ->check(CLI::Range(0, 99));
  latency->add_option("--timeout", o->timeout_s, "bound on the whole run [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  list.push_back({latency, [o](spdlog::logger& log) { return RunLatency(*o, log); }});
}

}  // namespace stiction::cli
