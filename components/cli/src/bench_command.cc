// `stiction bench latency`: a lockstep loop between a joint and a PD
// controller, two processes on the control-loop profile, for a bounded time;
// with --reference ddsperf, each round is followed by Cyclone's ddsperf
// ping/pong on the same machine, and the ratio is reported; with --reference
// fastdds, by a bare Fast DDS ping/pong on the loop's own QoS profiles (no
// stiction node code in it: `bench ping-pong-peer`, bench_ping_pong.cc), 64 B
// and 224 B (the TorqueCommand's size); `ddsperf,fastdds` (or `all`) runs both.

#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "stiction/cli/bench_ping_pong.h"
#include "stiction/cli/bench_topics.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/core/metrics.h"
#include "stiction/dds/loop_timing.h"
#include "stiction/dds/wakeup_probe.h"
#include "stiction/io/csv_table.h"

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
  int rt_priority{-1};             // -1: SCHED_FIFO 50 when run as root, else none
  std::string reference{"none"};   // none | ddsperf | fastdds | ddsperf,fastdds | all
  std::string ddsperf{"ddsperf"};  // the program (PATH is searched)
  int rounds{0};                   // 0: 3 with a reference, else 1
  int joint_cpu{-1};               // the joint's CPU (and the pings'); -1: any
  int control_cpu{-1};             // the controller's CPU (and the pongs'); -1: any
  std::string mlock;               // both nodes' --mlock ("": theirs by default)
};

// The parts of one lockstep round trip, in the order they happen. The round
// trip of cycle k runs from the joint's acceptance of the command answering
// state k-1 to its acceptance of the one answering state k; these segments
// partition it (their sum is the round trip of the cycle, exactly).
struct SegmentSpec {
  const char* name;
  const char* label;  // printed
  const char* what;   // latency.json
};
constexpr SegmentSpec kSegments[] = {
    {"plant_step", "plant step", "joint: command accepted -> every plant stepped"},
    {"state_fill", "state fill", "joint: plants stepped -> state write starts"},
    {"state_delivery", "state delivery",
     "joint's state write starts -> controller's listener has the sample (write call, "
     "transport, wake-up of the delivery thread, take)"},
    {"controller_entry", "controller entry", "controller: listener -> compensator starts"},
    {"compensator_step", "compensator step", "controller: the lane controller's update"},
    {"command_delivery", "command delivery",
     "controller's command write starts -> joint's listener has the sample"},
    {"joint_gate", "joint gate", "joint: listener -> command screened and accepted"},
};
constexpr std::size_t kSegmentCount = sizeof(kSegments) / sizeof(kSegments[0]);

// The write calls, which overlap the deliveries (the peer may take the sample
// before write() returns): not part of the partition.
constexpr SegmentSpec kWriteCalls[] = {
    {"state_write_call", "state write()", "joint: DataWriter::write of the state"},
    {"command_write_call", "command write()", "controller: DataWriter::write of the command"},
};
constexpr std::size_t kWriteCallCount = sizeof(kWriteCalls) / sizeof(kWriteCalls[0]);

// Per-cycle durations [us] of one or more rounds: segments[s][c], and the
// cycle's round trip (their sum).
struct Breakdown {
  std::vector<std::vector<double>> segments = std::vector<std::vector<double>>(kSegmentCount);
  std::vector<std::vector<double>> write_calls = std::vector<std::vector<double>>(kWriteCallCount);
  std::vector<double> round_trips;

  void Append(const Breakdown& other) {
    for (std::size_t i = 0; i < kSegmentCount; ++i) {
      segments[i].insert(segments[i].end(), other.segments[i].begin(), other.segments[i].end());
    }
    for (std::size_t i = 0; i < kWriteCallCount; ++i) {
      write_calls[i].insert(write_calls[i].end(), other.write_calls[i].begin(),
                            other.write_calls[i].end());
    }
    round_trips.insert(round_trips.end(), other.round_trips.begin(), other.round_trips.end());
  }
};

struct Quantiles {
  double median_us{0.0};
  double p99_us{0.0};
  double mean_us{0.0};
  double min_us{0.0};
  double max_us{0.0};
};

Quantiles QuantilesOf(std::vector<double> v) {
  Quantiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  const auto at = [&](double f) {
    return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
  };
  q.median_us = at(0.5);
  q.p99_us = at(0.99);
  q.min_us = v.front();
  q.max_us = v.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  q.mean_us = sum / static_cast<double>(v.size());
  return q;
}

nlohmann::json QuantilesJson(const Quantiles& q, const char* what) {
  return {{"median_us", q.median_us}, {"p99_us", q.p99_us}, {"mean_us", q.mean_us},
          {"min_us", q.min_us},       {"max_us", q.max_us}, {"what", what}};
}

// Joins the joint's and the controller's --timing files of `lane` in `dir`
// by sequence number (both stamp CLOCK_MONOTONIC of this host).
Breakdown ReadBreakdown(const std::string& dir, const std::string& lane) {
  const io::CsvTable joint = io::ReadCsvTable(dds::JointTimingCsv(dir, lane));
  const io::CsvTable control = io::ReadCsvTable(dds::ControlTimingCsv(dir, lane));
  const std::size_t j_seq = joint.Column("sequence");
  const std::size_t j_write = joint.Column("state_write_ns");
  const std::size_t j_written = joint.Column("state_written_ns");
  const std::size_t j_received = joint.Column("command_received_ns");
  const std::size_t j_taken = joint.Column("command_taken_ns");
  const std::size_t j_stepped = joint.Column("stepped_ns");
  const std::size_t c_seq = control.Column("sequence");
  const std::size_t c_received = control.Column("state_received_ns");
  const std::size_t c_start = control.Column("compute_start_ns");
  const std::size_t c_stop = control.Column("compute_stop_ns");
  const std::size_t c_written = control.Column("command_written_ns");
  // Sequences are 0..N-1, each once: index the controller's rows by them.
  std::vector<const std::vector<double>*> by_sequence;
  for (const std::vector<double>& row : control.rows) {
    const auto k = static_cast<std::size_t>(row[c_seq]);
    if (k >= by_sequence.size()) by_sequence.resize(k + 1, nullptr);
    by_sequence[k] = &row;
  }
  Breakdown b;
  const auto us = [](double from_ns, double to_ns) { return (to_ns - from_ns) * 1e-3; };
  for (std::size_t r = 1; r < joint.rows.size(); ++r) {
    const std::vector<double>& prev = joint.rows[r - 1];
    const std::vector<double>& j = joint.rows[r];
    const auto k = static_cast<std::size_t>(j[j_seq]);
    if (static_cast<std::size_t>(prev[j_seq]) + 1 != k || k >= by_sequence.size() ||
        by_sequence[k] == nullptr) {
      continue;
    }
    const std::vector<double>& c = *by_sequence[k];
    const double parts[kSegmentCount] = {
        us(prev[j_taken], prev[j_stepped]), us(prev[j_stepped], j[j_write]),
        us(j[j_write], c[c_received]),      us(c[c_received], c[c_start]),
        us(c[c_start], c[c_stop]),          us(c[c_stop], j[j_received]),
        us(j[j_received], j[j_taken])};
    for (std::size_t i = 0; i < kSegmentCount; ++i) b.segments[i].push_back(parts[i]);
    b.write_calls[0].push_back(us(j[j_write], j[j_written]));
    b.write_calls[1].push_back(us(c[c_stop], c[c_written]));
    b.round_trips.push_back(us(prev[j_taken], j[j_taken]));
  }
  if (b.round_trips.empty()) {
    throw std::runtime_error("no cycle of " + dir + "'s timing files joins (joint " +
                             std::to_string(joint.rows.size()) + " rows, controller " +
                             std::to_string(control.rows.size()) + ")");
  }
  return b;
}

nlohmann::json BreakdownJson(const Breakdown& b) {
  nlohmann::json segments = nlohmann::json::object();
  for (std::size_t i = 0; i < kSegmentCount; ++i) {
    segments[kSegments[i].name] = QuantilesJson(QuantilesOf(b.segments[i]), kSegments[i].what);
  }
  return segments;
}

// One measurement of the stiction loop (the joint's --stats), and its
// breakdown (the nodes' --timing).
struct LoopRound {
  double median_us{0.0};
  double p99_us{0.0};
  double max_us{0.0};
  double rate_hz{0.0};
  unsigned long long cycles{0};
  unsigned long long joint_loop_minor_faults{0};  // the joint's page faults in the loop
  double joint_rss_mib{0.0};                      // ... and its memory at the end
  double joint_locked_mib{0.0};
  Breakdown breakdown;
};

// One measurement of Cyclone's ddsperf ping/pong. ddsperf prints percentiles
// per second only; the figures are the medians over its seconds, the first
// (matching, warm-up) left out.
struct ReferenceRound {
  double median_us{0.0};
  double p99_us{0.0};
  int seconds{0};
  long long round_trips{0};
};

using core::Median;

LoopRound RunLoopRound(const LatencyOptions& o, const std::string& dir, int priority) {
  const std::string self = SelfExecutable();
  const std::string stats = dir + "/joint_stats.json";
  const std::string suffix = "_bench_" + std::to_string(getpid());
  std::vector<std::string> common = {"--config",       o.scenario,
                                     "--lane",         "pd",
                                     "--domain",       std::to_string(o.domain_id),
                                     "--topic-suffix", suffix,
                                     "--qos",          o.qos_file,
                                     "--duration",     std::to_string(o.duration_s)};
  if (priority > 0) {
    common.push_back("--rt-priority");
    common.push_back(std::to_string(priority));
  }
  if (!o.mlock.empty()) {
    common.push_back("--mlock");
    common.push_back(o.mlock);
  }
  const std::string control_profile = o.control_profile.empty() ? o.profile : o.control_profile;
  const auto with = [&](std::vector<std::string> head, const std::string& profile, int cpu) {
    std::vector<std::string> all = {self, "--log-level", "warn"};
    all.insert(all.end(), head.begin(), head.end());
    all.insert(all.end(), common.begin(), common.end());
    all.push_back("--profile");
    all.push_back(profile);
    if (cpu >= 0) {
      all.push_back("--cpu");
      all.push_back(std::to_string(cpu));
    }
    return all;
  };
  ProcessGroup group;
  group.Start("joint",
              InNetworkNamespace(o.joint_netns, with({"joint", "--mode", "lockstep", "--stats",
                                                      stats, "--timing", dir},
                                                     o.profile, o.joint_cpu)),
              dir + "/joint.log");
  group.Start("control",
              InNetworkNamespace(o.control_netns, with({"control", "--mode", "lockstep",
                                                        "--idle-exit", "10", "--timing", dir},
                                                       control_profile, o.control_cpu)),
              dir + "/control.log");
  WaitForGroupOrThrow(group, o.timeout_s, "bench latency");
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  LoopRound r;
  r.median_us = j.at("round_trip_median_us").get<double>();
  r.p99_us = j.at("round_trip_p99_us").get<double>();
  r.max_us = j.at("round_trip_max_us").get<double>();
  r.rate_hz = j.at("rate_hz").get<double>();
  r.cycles = j.at("cycles").get<unsigned long long>();
  r.joint_loop_minor_faults = j.at("loop_minor_faults").get<unsigned long long>();
  r.joint_rss_mib = j.at("rss_mib").get<double>();
  r.joint_locked_mib = j.at("locked_mib").get<double>();
  r.breakdown = ReadBreakdown(dir, "pd");
  return r;
}

// The ddsperf ping/pong arguments: 64-byte samples, reliable (ddsperf's
// default), waitset delivery, its own domain (next to the loop's).
std::uint32_t ReferenceDomain(const LatencyOptions& o) { return (o.domain_id + 1) % 233; }

std::vector<std::string> WithPriority(int priority, const std::string& chrt,
                                      std::vector<std::string> argv) {
  if (priority <= 0 || chrt.empty()) return argv;
  std::vector<std::string> all = {chrt, "-f", std::to_string(priority)};
  all.insert(all.end(), argv.begin(), argv.end());
  return all;
}

// ddsperf on the CPU of the node it stands for (taskset), when one is given.
std::vector<std::string> OnCpu(int cpu, std::vector<std::string> argv) {
  if (cpu < 0) return argv;
  const std::string taskset = FindProgram("taskset");
  if (taskset.empty()) throw std::runtime_error("--joint-cpu/--control-cpu: taskset not found");
  std::vector<std::string> all = {taskset, "-c", std::to_string(cpu)};
  all.insert(all.end(), argv.begin(), argv.end());
  return all;
}

// "... size 64 mean 53.1us min 18.8us 50% 27.2us 90% 39.6us 99% 1046.8us max 4937.6us cnt 9390"
ReferenceRound ParsePing(const std::string& log_path) {
  std::ifstream in(log_path);
  std::vector<double> medians;
  std::vector<double> p99s;
  ReferenceRound r;
  bool first = true;
  for (std::string line; std::getline(in, line);) {
    const std::size_t at50 = line.find(" 50% ");
    const std::size_t at99 = line.find(" 99% ");
    const std::size_t cnt = line.find(" cnt ");
    if (line.find(" size ") == std::string::npos || at50 == std::string::npos ||
        at99 == std::string::npos || cnt == std::string::npos) {
      continue;
    }
    if (first) {  // the second in which ping and pong matched
      first = false;
      continue;
    }
    medians.push_back(std::strtod(line.c_str() + at50 + 5, nullptr));
    p99s.push_back(std::strtod(line.c_str() + at99 + 5, nullptr));
    r.round_trips += std::strtoll(line.c_str() + cnt + 5, nullptr, 10);
  }
  if (medians.empty()) {
    throw std::runtime_error(
        "ddsperf ping printed no round-trip statistics after its first "
        "second (" +
        log_path + ": " + LastLogLine(log_path) + ")");
  }
  r.median_us = Median(medians);
  r.p99_us = Median(p99s);
  r.seconds = static_cast<int>(medians.size());
  return r;
}

ReferenceRound RunReferenceRound(const LatencyOptions& o, const std::string& ddsperf,
                                 const std::string& dir, int priority) {
  const std::string domain = std::to_string(ReferenceDomain(o));
  // +1 s for the matching second, which is left out.
  const std::string seconds = std::to_string(static_cast<int>(std::ceil(o.duration_s)) + 1);
  const std::string chrt = FindProgram("chrt");
  ProcessGroup group;
  // pong bounds itself too, in case this process is killed.
  group.Start(
      "ddsperf pong",
      OnCpu(o.control_cpu,
            WithPriority(priority, chrt,
                         {ddsperf, "-i", domain, "-D",
                          std::to_string(static_cast<int>(o.duration_s) + 30), "pong", "waitset"})),
      dir + "/ddsperf_pong.log");
  ProcessGroup ping;
  ping.Start("ddsperf ping",
             OnCpu(o.joint_cpu, WithPriority(priority, chrt,
                                             {ddsperf, "-i", domain, "-D", seconds, "-Qminmatch:1",
                                              "-Qinitwait:10", "ping", "size", "64", "waitset"})),
             dir + "/ddsperf_ping.log");
  WaitForGroupOrThrow(ping, o.timeout_s, "ddsperf ping");
  group.StopAll();
  return ParsePing(dir + "/ddsperf_ping.log");
}

// The bare Fast DDS ping/pong sizes: ddsperf's, and the TorqueCommand's.
constexpr int kFastDdsSizes[] = {64, 224};

// One bare Fast DDS ping/pong (`bench ping-pong-peer`): as many round trips as
// the stiction round has cycles, on the loop's QoS file and profiles, its
// SCHED_FIFO priority and CPUs (ping where the joint runs, pong where the
// controller does), the loop's domain (the nodes have exited).
ReferenceRound RunFastDdsRound(const LatencyOptions& o, const std::string& dir, int priority,
                               int size_bytes) {
  const std::string self = SelfExecutable();
  const std::string suffix = "_fastdds_" + std::to_string(getpid());
  const std::string tag = "fastdds_" + std::to_string(size_bytes);
  const long long round_trips = std::max(100LL, std::llround(o.duration_s * 1e3));
  const auto argv = [&](const std::string& role, int cpu) {
    std::vector<std::string> all = {self,
                                    "--log-level",
                                    "warn",
                                    "bench",
                                    "ping-pong-peer",
                                    "--role",
                                    role,
                                    "--size",
                                    std::to_string(size_bytes),
                                    "--domain",
                                    std::to_string(o.domain_id),
                                    "--topic-suffix",
                                    suffix,
                                    "--qos",
                                    o.qos_file,
                                    "--profile",
                                    o.profile,
                                    "--rt-priority",
                                    std::to_string(priority),
                                    "--cpu",
                                    std::to_string(cpu),
                                    "--round-trips",
                                    std::to_string(round_trips),
                                    "--timeout",  // inside the bench's own bound: says why
                                    std::to_string(0.8 * o.timeout_s)};
    all.push_back("--out");
    all.push_back(dir + "/" + tag + "_" + role + ".json");
    return all;
  };
  ProcessGroup group;  // stops both on any failure (and with this process)
  group.Start("fastdds pong", argv("pong", o.control_cpu), dir + "/" + tag + "_pong.log");
  group.Start("fastdds ping", argv("ping", o.joint_cpu), dir + "/" + tag + "_ping.log");
  WaitForGroupOrThrow(group, o.timeout_s, "bare Fast DDS ping/pong");
  std::ifstream in(dir + "/" + tag + "_ping.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ReferenceRound r;
  r.median_us = j.at("median_us").get<double>();
  r.p99_us = j.at("p99_us").get<double>();
  r.round_trips = j.at("round_trips").get<long long>();
  return r;
}

int RunLatency(const LatencyOptions& o, spdlog::logger& log) {
  const bool with_reference =
      o.reference == "ddsperf" || o.reference == "ddsperf,fastdds" || o.reference == "all";
  const bool with_fastdds =
      o.reference == "fastdds" || o.reference == "ddsperf,fastdds" || o.reference == "all";
  const int rounds = o.rounds > 0 ? o.rounds : (with_reference || with_fastdds ? 3 : 1);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + o.out_dir + "': " + ec.message());
  std::string ddsperf;
  std::string reference_problem;
  if (with_reference) {
    ddsperf = FindProgram(o.ddsperf);
    if (ddsperf.empty()) {
      reference_problem = o.ddsperf + " not found (Debian package cyclonedds-tools)";
      log.warn("--reference ddsperf: {}; writing stiction's own figures only", reference_problem);
    }
  }
  const int priority = o.rt_priority >= 0 ? o.rt_priority : (geteuid() == 0 ? 50 : 0);
  const std::string control_profile = o.control_profile.empty() ? o.profile : o.control_profile;
  log.info(
      "bench latency: lockstep joint + pd controller, {} s simulated, profiles {} / {} ({}), "
      "SCHED_FIFO {}, {} round(s){}{}",
      o.duration_s, o.profile, control_profile, o.qos_file, priority, rounds,
      ddsperf.empty() ? "" : ", each followed by ddsperf ping/pong (64 B, reliable, waitset)",
      with_fastdds ? ", and by a bare Fast DDS ping/pong (64 B, 224 B)" : "");

  std::vector<LoopRound> loop;
  std::vector<ReferenceRound> reference;
  std::vector<std::vector<ReferenceRound>> fastdds(std::size(kFastDdsSizes));
  std::string fastdds_problem;
  nlohmann::json per_round = nlohmann::json::array();
  for (int r = 0; r < rounds; ++r) {
    const std::string dir = rounds == 1 ? o.out_dir : o.out_dir + "/round-" + std::to_string(r + 1);
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir + "': " + ec.message());
    loop.push_back(RunLoopRound(o, dir, priority));
    nlohmann::json round = {{"median_us", loop.back().median_us},
                            {"p99_us", loop.back().p99_us},
                            {"rate_hz", loop.back().rate_hz},
                            {"joint_loop_minor_faults", loop.back().joint_loop_minor_faults},
                            {"joint_rss_mib", loop.back().joint_rss_mib},
                            {"joint_locked_mib", loop.back().joint_locked_mib},
                            {"segments", BreakdownJson(loop.back().breakdown)}};
    if (!ddsperf.empty()) {
      reference.push_back(RunReferenceRound(o, ddsperf, dir, priority));
      round["reference_median_us"] = reference.back().median_us;
      round["reference_p99_us"] = reference.back().p99_us;
      round["ratio"] = loop.back().median_us / reference.back().median_us;
      round["ratio_p99"] = loop.back().p99_us / reference.back().p99_us;
    }
    for (std::size_t s = 0; with_fastdds && fastdds_problem.empty() && s < fastdds.size(); ++s) {
      try {
        fastdds[s].push_back(RunFastDdsRound(o, dir, priority, kFastDdsSizes[s]));
      } catch (const std::exception& e) {
        fastdds_problem = e.what();
        log.warn("--reference fastdds: {}; writing the other figures only", fastdds_problem);
        break;
      }
      const std::string key = s == 0 ? "fastdds" : "fastdds_" + std::to_string(kFastDdsSizes[s]);
      const ReferenceRound& f = fastdds[s].back();
      round[key + "_median_us"] = f.median_us;
      round[key + "_p99_us"] = f.p99_us;
      round[key + "_round_trips"] = f.round_trips;
      round["ratio_to_" + key] = loop.back().median_us / f.median_us;
      round["ratio_to_" + key + "_p99"] = loop.back().p99_us / f.p99_us;
    }
    per_round.push_back(round);
  }
  const auto median_of = [](const auto& rounds_of, auto field) {
    std::vector<double> v;
    for (const auto& x : rounds_of) v.push_back(field(x));
    return Median(v);
  };
  const double median_us = median_of(loop, [](const LoopRound& x) { return x.median_us; });
  const double p99_us = median_of(loop, [](const LoopRound& x) { return x.p99_us; });
  double max_us = 0.0;
  unsigned long long cycles = 0;
  for (const LoopRound& x : loop) {
    max_us = std::max(max_us, x.max_us);
    cycles += x.cycles;
  }
  const double rate_hz = median_of(loop, [](const LoopRound& x) { return x.rate_hz; });
  Breakdown all;
  for (const LoopRound& x : loop) all.Append(x.breakdown);
  nlohmann::json write_calls = nlohmann::json::object();
  for (std::size_t i = 0; i < kWriteCallCount; ++i) {
    write_calls[kWriteCalls[i].name] =
        QuantilesJson(QuantilesOf(all.write_calls[i]), kWriteCalls[i].what);
  }
  const Quantiles joined = QuantilesOf(all.round_trips);
  nlohmann::json result = {{"median_us", median_us},
                           {"p99_us", p99_us},
                           {"max_us", max_us},
                           {"rate_hz", rate_hz},
                           {"cycles", cycles},
                           {"rounds", per_round},
                           {"segments", BreakdownJson(all)},
                           {"segments_round_trip",
                            QuantilesJson(joined,
                                          "the round trip of the cycles the segments cover (their "
                                          "sum), from the same stamps")},
                           {"segments_what",
                            "one lockstep round trip in parts, from the nodes' --timing stamps "
                            "(steady clock) joined by sequence number, over every cycle of "
                            "every round (cycle 0 left out); the parts partition the round "
                            "trip: their means sum to segments_round_trip.mean_us"},
                           {"write_calls", write_calls},
                           {"profile", o.profile},
                           {"control_profile", control_profile},
                           {"joint_netns", o.joint_netns},
                           {"control_netns", o.control_netns},
                           {"sched_fifo_priority", priority},
                           {"joint_cpu", o.joint_cpu},
                           {"control_cpu", o.control_cpu},
                           {"mlock", o.mlock.empty() ? std::string("nodes' default") : o.mlock},
                           {"qos_file", o.qos_file},
                           {"reference", o.reference},
                           {"what",
                            "state write -> answering command taken, in the joint; "
                            "lockstep, joint and pd controller in two processes; with several "
                            "rounds the medians of the rounds' figures (max: the largest)"}};
  if (with_reference) {
    result["reference_median_us"] = nullptr;
    result["reference_p99_us"] = nullptr;
    result["ratio"] = nullptr;
    result["ratio_p99"] = nullptr;
    if (!reference.empty()) {
      std::vector<double> ratios;
      std::vector<double> ratios_p99;
      for (const nlohmann::json& round : per_round) {
        ratios.push_back(round.at("ratio").get<double>());
        ratios_p99.push_back(round.at("ratio_p99").get<double>());
      }
      result["reference_median_us"] =
          median_of(reference, [](const ReferenceRound& x) { return x.median_us; });
      result["reference_p99_us"] =
          median_of(reference, [](const ReferenceRound& x) { return x.p99_us; });
      result["ratio"] = Median(ratios);
      result["ratio_p99"] = Median(ratios_p99);
      result["reference_what"] =
          "Cyclone ddsperf ping/pong, 64 B, reliable, waitset, same SCHED_FIFO priority, its own "
          "domain " +
          std::to_string(ReferenceDomain(o)) +
          ", run after each stiction round; ddsperf prints percentiles per second, so its "
          "median and p99 are the medians over its seconds (the first, matching, left out); "
          "ratio: the median over the rounds of stiction's median / ddsperf's median";
    } else {
      result["reference_problem"] = reference_problem;
    }
  }
  // Figures of the sizes whose every round ran (a failed round leaves them out).
  std::vector<std::size_t> fastdds_done;
  for (std::size_t s = 0; with_fastdds && s < fastdds.size(); ++s) {
    if (fastdds[s].size() == loop.size()) fastdds_done.push_back(s);
  }
  if (with_fastdds) {
    for (std::size_t s = 0; s < fastdds.size(); ++s) {
      const std::string key = s == 0 ? "fastdds" : "fastdds_" + std::to_string(kFastDdsSizes[s]);
      result[key + "_median_us"] = nullptr;
      result[key + "_p99_us"] = nullptr;
      result["ratio_to_" + key] = nullptr;
      result["ratio_to_" + key + "_p99"] = nullptr;
    }
    for (const std::size_t s : fastdds_done) {
      const std::string key = s == 0 ? "fastdds" : "fastdds_" + std::to_string(kFastDdsSizes[s]);
      std::vector<double> ratios;
      std::vector<double> ratios_p99;
      for (const nlohmann::json& round : per_round) {
        ratios.push_back(round.at("ratio_to_" + key).get<double>());
        ratios_p99.push_back(round.at("ratio_to_" + key + "_p99").get<double>());
      }
      result[key + "_median_us"] =
          median_of(fastdds[s], [](const ReferenceRound& x) { return x.median_us; });
      result[key + "_p99_us"] =
          median_of(fastdds[s], [](const ReferenceRound& x) { return x.p99_us; });
      result["ratio_to_" + key] = Median(ratios);
      result["ratio_to_" + key + "_p99"] = Median(ratios_p99);
    }
    result["fastdds_what"] =
        "bare Fast DDS ping/pong (stiction bench ping-pong-peer), no stiction node code: a "
        "plain fixed-size sample, fastdds_*: 64 B, fastdds_224_*: 224 B (the TorqueCommand's "
        "size), on the loop's QoS file and profiles (" +
        o.profile +
        "), received by the same on_data_available listener as the nodes, ping writing the "
        "next sample from its listener as the joint does; the nodes' SCHED_FIFO priority and "
        "CPUs; as many round trips as the stiction round has cycles (after 100), run after "
        "each stiction round; ratio_to_fastdds: the median over the rounds of stiction's median "
        "/ the bare median";
    if (!fastdds_problem.empty()) result["fastdds_problem"] = fastdds_problem;
  }
  WriteFileAtomically(o.out_dir + "/latency.json", result.dump(2) + "\n");
  std::printf(
      "lockstep round trip: median %.1f us, p99 %.1f us, max %.1f us; %.0f cycles/s "
      "(%llu cycles) -> %s/latency.json\n",
      median_us, p99_us, max_us, rate_hz, cycles, o.out_dir.c_str());
  std::printf("round trip in parts (%zu cycles), median / p99 us:\n", all.round_trips.size());
  double sum_of_medians = 0.0;
  for (std::size_t i = 0; i < kSegmentCount; ++i) {
    const Quantiles q = QuantilesOf(all.segments[i]);
    sum_of_medians += q.median_us;
    std::printf("  %-17s %8.1f / %8.1f\n", kSegments[i].label, q.median_us, q.p99_us);
  }
  std::printf("  %-17s %8.1f (round trip of these cycles: median %.1f, p99 %.1f)\n",
              "sum of medians", sum_of_medians, joined.median_us, joined.p99_us);
  for (std::size_t i = 0; i < kWriteCallCount; ++i) {
    const Quantiles q = QuantilesOf(all.write_calls[i]);
    std::printf("  (%s %.1f / %.1f, overlaps the delivery)\n", kWriteCalls[i].label, q.median_us,
                q.p99_us);
  }
  if (!reference.empty()) {
    std::printf(
        "ddsperf ping/pong (64 B, reliable): median %.1f us, p99 %.1f us; ratio %.2f (p99 "
        "%.2f), median of %d round(s)\n",
        result["reference_median_us"].get<double>(), result["reference_p99_us"].get<double>(),
        result["ratio"].get<double>(), result["ratio_p99"].get<double>(), rounds);
  }
  for (const std::size_t s : fastdds_done) {
    const std::string key = s == 0 ? "fastdds" : "fastdds_" + std::to_string(kFastDdsSizes[s]);
    std::printf(
        "bare Fast DDS ping/pong (%d B, reliable, %s): median %.1f us, p99 %.1f us; ratio %.2f "
        "(p99 %.2f), median of %d round(s)\n",
        kFastDdsSizes[s], o.profile.c_str(), result[key + "_median_us"].get<double>(),
        result[key + "_p99_us"].get<double>(), result["ratio_to_" + key].get<double>(),
        result["ratio_to_" + key + "_p99"].get<double>(), rounds);
  }
  if (!fastdds_problem.empty()) {
    std::printf("bare Fast DDS ping/pong: not measured (%s)\n", fastdds_problem.c_str());
  }
  std::fflush(stdout);
  return kExitOk;
}

// `stiction bench wakeup`: what the machine's timer gives a loop with nothing
// to do — a SCHED_FIFO thread (as root) sleeping to an absolute 1 ms
// schedule, as the joint's real-time loop does. The baseline a real-time
// run's late wake-ups are read against: on a quiet host a handful in 10 000,
// on a host whose hypervisor is busy, hundreds.
struct WakeupOptions {
  double duration_s{5.0};
  double period_ms{1.0};
  int rt_priority{-1};  // -1: 50 as root, else none
  std::string out_file;
};

int RunWakeup(const WakeupOptions& o, spdlog::logger& log) {
  const int priority = o.rt_priority >= 0 ? o.rt_priority : (geteuid() == 0 ? 50 : 0);
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      log.warn("bench wakeup: cannot set SCHED_FIFO {}: running at normal priority", priority);
    }
  }
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(o.period_ms * 1e6));
  const auto periods = static_cast<std::size_t>(std::llround(o.duration_s * 1e3 / o.period_ms));
  const dds::WakeupLateness w = dds::MeasureWakeupLateness(periods, period_ns);
  const nlohmann::json result = {{"periods", w.periods},
                                 {"period_ms", o.period_ms},
                                 {"sched_fifo_priority", priority},
                                 {"late_wakeups", w.late},
                                 {"late_percent", w.late_percent()},
                                 {"median_lateness_us", w.median_us},
                                 {"p99_lateness_us", w.p99_us},
                                 {"max_lateness_us", w.max_us}};
  if (!o.out_file.empty()) WriteFileAtomically(o.out_file, result.dump(2) + "\n");
  std::printf(
      "bench wakeup: %zu periods of %.3f ms (SCHED_FIFO %d): %zu late by more than half a period "
      "(%.2f %%); lateness median %.0f us, p99 %.0f us, max %.0f us\n",
      w.periods, o.period_ms, priority, w.late, w.late_percent(), w.median_us, w.p99_us, w.max_us);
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
      "  stiction bench latency --duration 10 --reference ddsperf\n"
      "  stiction bench latency --duration 10 --reference all\n"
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
  latency
      ->add_option("--reference", o->reference,
                   "ddsperf: after each round, Cyclone's ddsperf ping/pong (64 B, reliable) on "
                   "the next domain; latency.json gets reference_median_us and ratio. fastdds: "
                   "a bare Fast DDS ping/pong on the same QoS profiles (64 B and 224 B); gets "
                   "fastdds_median_us and ratio_to_fastdds. ddsperf,fastdds or all: both")
      ->check(CLI::IsMember({"none", "ddsperf", "fastdds", "ddsperf,fastdds", "all"}))
      ->capture_default_str();
  latency->add_option("--ddsperf", o->ddsperf, "the ddsperf program (PATH is searched)")
      ->capture_default_str();
  latency->add_option("--rounds", o->rounds, "rounds (default: 3 with --reference, else 1)")
      ->check(CLI::Range(1, 100));
  latency
      ->add_option("--joint-cpu", o->joint_cpu,
                   "run the joint (and ddsperf ping) on this CPU (the joint's --cpu; taskset)")
      ->check(CLI::Range(0, 1023));
  latency
      ->add_option("--control-cpu", o->control_cpu,
                   "run the controller (and ddsperf pong) on this CPU")
      ->check(CLI::Range(0, 1023));
  latency
      ->add_option("--mlock", o->mlock,
                   "both nodes' --mlock: off | start | loop (default: the nodes' own)")
      ->check(CLI::IsMember({"off", "start", "loop"}));
  latency->add_option("--timeout", o->timeout_s, "bound on each run [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  list.push_back({latency, [o](spdlog::logger& log) { return RunLatency(*o, log); }});

  auto w = std::make_shared<WakeupOptions>();
  CLI::App* wakeup = bench->add_subcommand(
      "wakeup",
      "The machine's timer, for reading real-time results against: a SCHED_FIFO thread\n"
      "(as root) sleeping to an absolute schedule, as the joint's loop does, and how late\n"
      "it wakes (no DDS, nothing else to do).\n"
      "Example:\n"
      "  stiction bench wakeup --duration 5");
  wakeup->add_option("--duration", w->duration_s, "seconds")
      ->check(PositiveNumber())
      ->capture_default_str();
  wakeup->add_option("--period-ms", w->period_ms, "period [ms]")
      ->check(PositiveNumber())
      ->capture_default_str();
  wakeup
      ->add_option("--rt-priority", w->rt_priority,
                   "SCHED_FIFO priority (0: none; default 50 as root)")
      ->check(CLI::Range(0, 99));
  wakeup->add_option("--out", w->out_file, "also write the result as JSON to FILE");
  list.push_back({wakeup, [w](spdlog::logger& log) { return RunWakeup(*w, log); }});

  AddBenchTopicsCommands(bench, list);
  AddBenchPingPongPeer(bench, list);
}

}  // namespace stiction::cli
