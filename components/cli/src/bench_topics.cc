// `stiction bench topics` (issue 15, "Topics"): the nodes' per-lane topics
// against one keyed topic per kind with the lane as the key, on N lanes in
// lockstep between two processes (a joint side and a controller side, one
// participant each, as multi-lane nodes are), on the control-loop profile.
//
//   per-lane: N JointState topics + N TorqueCommand topics
//             (stiction/<lane>/joint_state, as dds::LaneTopicsFor names them);
//   keyed:    one KeyedJointState topic + one KeyedTorqueCommand topic
//             (idl/bench/keyed_lanes.idl: the same fields, lane_id the key).
//
// Per run it measures the discovery time (from the starter's clock when it
// started the process to all of the process's endpoints matched), the CPU
// time of each process over the measured cycles (getrusage, every thread),
// and the round trip of each cycle (every lane's state written -> every
// lane's answer in). A third layout is the control: per-lane topics with
// data-sharing off (see Layout). The layouts alternate (per-lane, keyed,
// control, per-lane, ...) and the summary is the median over the
// repetitions and the ratio keyed / per-lane. The peers are `stiction bench topics-peer` (hidden).

#include "stiction/cli/bench_topics.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "stiction/bench_wire/keyed_lanesPubSubTypes.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/core/metrics.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/lane_topics.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/writer.h"
#include "stiction/wire/stictionPubSubTypes.h"

namespace stiction::cli {

namespace {

// kPerLaneNoDataSharing is the control: per-lane topics with data-sharing
// off. Fast DDS 2.9 never uses data-sharing for a keyed type (its AUTO mode
// falls back to the transports for a type with a key), so the keyed layout
// runs over the shared-memory transport; the control tells what of the
// difference is the keys and what is the delivery path.
enum class Layout { kPerLane, kKeyed, kPerLaneNoDataSharing };
constexpr Layout kLayouts[] = {Layout::kPerLane, Layout::kKeyed, Layout::kPerLaneNoDataSharing};

const char* LayoutName(Layout layout) {
  switch (layout) {
    case Layout::kKeyed:
      return "keyed";
    case Layout::kPerLaneNoDataSharing:
      return "per-lane-no-data-sharing";
    case Layout::kPerLane:
      break;
  }
  return "per-lane";
}

Layout LayoutOf(const std::string& name) {
  for (const Layout l : kLayouts)
    if (name == LayoutName(l)) return l;
  return Layout::kPerLane;
}

// One side of one run (`stiction bench topics-peer`).
struct PeerOptions {
  std::string role{"joint"};  // joint | controller
  std::string layout{"per-lane"};
  int lanes{16};
  int cycles{2000};  // measured cycles
  int warmup{200};   // cycles before them, not measured
  std::uint32_t domain_id{0};
  std::string topic_suffix;
  std::string qos_file;
  std::string profile{"control_loop"};
  std::int64_t spawned_ns{0};  // the starter's steady clock when it started this process
  std::string out_file;
  int rt_priority{0};
  double timeout_s{60.0};
  bool loans{false};  // write through loan_sample, take with loans
};

// The whole benchmark (`stiction bench topics`).
struct TopicsOptions {
  std::string out_dir{"out/bench-topics"};
  std::string qos_file;
  std::string profile{"control_loop"};
  int lanes{16};
  int cycles{5000};
  int warmup{500};
  int repetitions{5};
  std::uint32_t domain_id{0};
  std::string topic_suffix;
  double timeout_s{120.0};
  int rt_priority{-1};  // -1: SCHED_FIFO 50 as root, else none
  bool loans{false};    // both peers: loaned samples (see PeerOptions)
};

// User + system CPU time of this process (every thread) [s].
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// The q-quantile of sorted, non-empty `v` (the index q·(n−1), rounded down,
// as the joint node reports its round trips).
double QuantileOfSorted(const std::vector<double>& v, double q) {
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double MillisSince(std::int64_t from_ns, std::int64_t to_ns) {
  return static_cast<double>(to_ns - from_ns) * 1e-6;
}

// Lane names bench_l00, bench_l01, ... and their wire ids (dds::LaneId, as
// the nodes use: the key of the keyed layout).
std::vector<std::uint32_t> LaneIds(int lanes) {
  std::vector<std::uint32_t> ids;
  for (int i = 0; i < lanes; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "bench_l%02d", i);
    ids.push_back(dds::LaneId(name));
  }
  return ids;
}

std::size_t IndexOf(const std::vector<std::uint32_t>& ids, std::uint32_t id) {
  return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
}

struct TopicNames {
  std::vector<std::string> state;    // one per lane, or one
  std::vector<std::string> command;  // one per lane, or one
};

TopicNames TopicsOf(Layout layout, int lanes, const std::string& suffix) {
  TopicNames t;
  if (layout == Layout::kKeyed) {
    t.state.push_back("stiction/keyed/joint_state" + suffix);
    t.command.push_back("stiction/keyed/torque_command" + suffix);
    return t;
  }
  for (int i = 0; i < lanes; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "bench_l%02d", i);
    const dds::LaneTopics lane = dds::LaneTopicsFor(name, suffix);
    t.state.push_back(lane.joint_state);
    t.command.push_back(lane.torque_command);
  }
  return t;
}

// Waits (polling every millisecond) until `matched()` or the deadline;
// returns the steady clock when it was, throws naming `what` otherwise.
template <typename Matched>
std::int64_t WaitForMatch(Matched matched, double timeout_s, const std::string& what) {
  const std::int64_t deadline_ns =
      dds::SteadyClockNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (!matched()) {
    if (dds::SteadyClockNs() > deadline_ns) {
      throw std::runtime_error(what + ": endpoints not matched within " +
                               std::to_string(timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return dds::SteadyClockNs();
}

// The joint's side of one cycle: which lanes answered state k. Commands
// arrive on Fast DDS delivery threads (one per reader); the loop waits.
class Answers {
 public:
  explicit Answers(std::size_t lanes) : answered_(lanes, 0) {}

  void Begin(std::uint64_t k) {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = k;
    std::fill(answered_.begin(), answered_.end(), 0);
    count_ = 0;
  }

  void Answer(std::size_t lane, std::uint64_t answers_sequence) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lane >= answered_.size() || answers_sequence != current_ || answered_[lane] != 0) return;
    answered_[lane] = 1;
    if (++count_ == answered_.size()) all_.notify_one();
  }

  // True when every lane answered within `timeout`.
  bool WaitAll(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return all_.wait_for(lock, timeout, [this] { return count_ == answered_.size(); });
  }

  std::size_t FirstUnanswered() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<std::size_t>(std::find(answered_.begin(), answered_.end(), 0) -
                                    answered_.begin());
  }

 private:
  std::mutex mutex_;
  std::condition_variable all_;
  std::uint64_t current_{~0ULL};
  std::vector<unsigned char> answered_;
  std::size_t count_{0};
};

// What both peers build the same way: writer and reader options of the
// layout (the profile's QoS; keyed: sized for the lanes; the control layout
// with data-sharing off), a writer per topic, and "every endpoint matched".
dds::WriterOptions WriterOptionsOf(const dds::NodeQos& qos, Layout layout, std::int32_t instances) {
  dds::WriterOptions wo;
  wo.profile = qos.writer_profile;
  wo.max_instances = instances;
  wo.data_sharing_off = layout == Layout::kPerLaneNoDataSharing;
  return wo;
}

dds::ReaderOptions ReaderOptionsOf(const dds::NodeQos& qos, Layout layout, std::int32_t instances) {
  dds::ReaderOptions ro;
  ro.profile = qos.reader_profile;
  ro.mode = dds::ReceiveMode::kCallback;
  ro.max_instances = instances;
  ro.data_sharing_off = layout == Layout::kPerLaneNoDataSharing;
  return ro;
}

template <typename PubSub>
std::vector<std::unique_ptr<dds::Writer<PubSub>>> MakeWriters(dds::Participant& participant,
                                                              const std::vector<std::string>& names,
                                                              const dds::WriterOptions& wo) {
  std::vector<std::unique_ptr<dds::Writer<PubSub>>> writers;
  for (const std::string& topic : names) {
    writers.push_back(std::make_unique<dds::Writer<PubSub>>(participant, topic, wo));
  }
  return writers;
}

// --loans: the writes that found no loan (and wrote a copy instead).
template <typename Writers>
unsigned long long UnloanedWrites(const Writers& writers) {
  unsigned long long n = 0;
  for (const auto& w : writers) n += w->unloaned_writes();
  return n;
}

template <typename Writers, typename Readers>
bool AllMatched(const Writers& writers, const Readers& readers) {
  for (const auto& w : writers)
    if (w->MatchedReaders() < 1) return false;
  for (const auto& r : readers)
    if (r->MatchedWriters() < 1) return false;
  return true;
}

template <typename StatePubSub, typename CommandPubSub>
nlohmann::json RunJointPeer(const PeerOptions& o, const dds::NodeQos& qos,
                            const std::shared_ptr<spdlog::logger>& log) {
  using State = typename StatePubSub::type;
  using Command = typename CommandPubSub::type;
  const Layout layout = LayoutOf(o.layout);
  const bool keyed = layout == Layout::kKeyed;
  const TopicNames topics = TopicsOf(layout, o.lanes, o.topic_suffix);
  const std::vector<std::uint32_t> ids = LaneIds(o.lanes);
  const std::int32_t instances = keyed ? o.lanes : 0;
  const auto lanes = static_cast<std::size_t>(o.lanes);

  const std::int64_t participant_ns = dds::SteadyClockNs();
  dds::ParticipantOptions po;
  po.domain_id = o.domain_id;
  po.profile = qos.participant_profile;
  dds::Participant participant(po, log);
  const auto writers =
      MakeWriters<StatePubSub>(participant, topics.state, WriterOptionsOf(qos, layout, instances));
  Answers answers(lanes);
  std::vector<std::unique_ptr<dds::Reader<CommandPubSub>>> readers;
  for (std::size_t r = 0; r < topics.command.size(); ++r) {
    dds::ReaderOptions ro = ReaderOptionsOf(qos, layout, instances);
    ro.loans = o.loans;
    ro.on_sample = [&answers, &ids, keyed, r](const void* sample, std::uint64_t /*source*/) {
      const Command& c = *static_cast<const Command*>(sample);
      answers.Answer(keyed ? IndexOf(ids, c.lane_id()) : r, c.answers_sequence());
    };
    readers.push_back(
        std::make_unique<dds::Reader<CommandPubSub>>(participant, topics.command[r], ro));
  }
  const std::int64_t matched_ns =
      WaitForMatch([&] { return AllMatched(writers, readers); }, o.timeout_s, "joint");

  std::vector<State> states(lanes);
  for (std::size_t i = 0; i < lanes; ++i) states[i].lane_id(ids[i]);
  unsigned long long resends = 0;
  unsigned long long refused_writes = 0;
  const auto publish = [&](std::uint64_t k) {
    for (std::size_t i = 0; i < lanes; ++i) {
      const auto fill = [&](State& s) {
        s.lane_id(ids[i]);
        s.sequence(k);
        s.sim_time_s(static_cast<double>(k) * 1e-3);
        s.measured_position_rad(0.05 * static_cast<double>(i) / static_cast<double>(lanes));
        s.source_stamp_ns(dds::SteadyClockNs());
      };
      auto& writer = *writers[keyed ? 0 : i];
      bool written = false;
      if (o.loans) {
        written = writer.WriteLoaned(fill);
      } else {
        fill(states[i]);
        written = writer.Write(states[i]);
      }
      if (!written) ++refused_writes;
    }
  };
  const int total = o.warmup + o.cycles;
  std::vector<double> round_trips_us;
  round_trips_us.reserve(static_cast<std::size_t>(o.cycles));
  double cpu_start_s = 0.0;
  std::int64_t wall_start_ns = 0;
  for (int k = 0; k < total; ++k) {
    if (k == o.warmup) {
      cpu_start_s = ProcessCpuSeconds();
      wall_start_ns = dds::SteadyClockNs();
    }
    const auto sent = std::chrono::steady_clock::now();
    answers.Begin(static_cast<std::uint64_t>(k));
    publish(static_cast<std::uint64_t>(k));
    // A state written just as a reader matches can be missed: resent after
    // 100 ms without every answer, as the joint node does.
    while (!answers.WaitAll(std::chrono::milliseconds(100))) {
      if (std::chrono::steady_clock::now() - sent > std::chrono::seconds(5)) {
        throw std::runtime_error("joint: cycle " + std::to_string(k) + ": lane " +
                                 std::to_string(answers.FirstUnanswered()) +
                                 " did not answer within 5 s");
      }
      ++resends;
      publish(static_cast<std::uint64_t>(k));
    }
    if (k >= o.warmup) {
      round_trips_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - sent)
              .count());
    }
  }
  const double cpu_s = ProcessCpuSeconds() - cpu_start_s;
  const std::int64_t end_ns = dds::SteadyClockNs();
  const double wall_s = static_cast<double>(end_ns - wall_start_ns) * 1e-9;
  std::vector<double> sorted = round_trips_us;
  std::sort(sorted.begin(), sorted.end());
  return {{"role", "joint"},
          {"layout", o.layout},
          {"lanes", o.lanes},
          {"cycles", o.cycles},
          {"warmup", o.warmup},
          {"state_topics", topics.state.size()},
          {"command_topics", topics.command.size()},
          {"discovery_ms", MillisSince(o.spawned_ns, matched_ns)},
          {"discovery_from_participant_ms", MillisSince(participant_ns, matched_ns)},
          {"cpu_s", cpu_s},
          {"cpu_total_s", ProcessCpuSeconds()},
          {"wall_s", wall_s},
          {"round_trip_median_us", QuantileOfSorted(sorted, 0.5)},
          {"round_trip_p99_us", QuantileOfSorted(sorted, 0.99)},
          {"round_trip_max_us", sorted.back()},
          {"resends", resends},
          {"refused_writes", refused_writes},
          {"unloaned_writes", UnloanedWrites(writers)}};
}

// The controller's side: answers each lane's state on the delivery thread
// (as the controller node does) and notes the CPU clock at the first
// measured state and at the last lane's last answer.
class Progress {
 public:
  Progress(std::size_t lanes, std::uint64_t warmup, std::uint64_t last)
      : finished_(lanes, 0), warmup_(warmup), last_(last) {}

  void OnState(std::uint64_t sequence) {
    if (sequence >= warmup_ && !started_.exchange(true)) cpu_start_s_ = ProcessCpuSeconds();
  }

  void OnAnswered(std::size_t lane, std::uint64_t sequence) {
    if (sequence != last_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (lane >= finished_.size() || finished_[lane] != 0) return;
    finished_[lane] = 1;
    if (++finished_count_ == finished_.size()) {
      cpu_s_ = ProcessCpuSeconds() - cpu_start_s_;
      done_.notify_one();
    }
  }

  bool WaitDone(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return done_.wait_for(lock, timeout, [this] { return finished_count_ == finished_.size(); });
  }

  double cpu_s() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cpu_s_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<unsigned char> finished_;
  std::size_t finished_count_{0};
  std::atomic<bool> started_{false};
  double cpu_start_s_{0.0};  // written once, before any OnAnswered of the last cycle
  double cpu_s_{0.0};
  std::uint64_t warmup_;
  std::uint64_t last_;
};

template <typename StatePubSub, typename CommandPubSub>
nlohmann::json RunControllerPeer(const PeerOptions& o, const dds::NodeQos& qos,
                                 const std::shared_ptr<spdlog::logger>& log) {
  using State = typename StatePubSub::type;
  using Command = typename CommandPubSub::type;
  const Layout layout = LayoutOf(o.layout);
  const bool keyed = layout == Layout::kKeyed;
  const TopicNames topics = TopicsOf(layout, o.lanes, o.topic_suffix);
  const std::vector<std::uint32_t> ids = LaneIds(o.lanes);
  const std::int32_t instances = keyed ? o.lanes : 0;
  const auto lanes = static_cast<std::size_t>(o.lanes);

  const std::int64_t participant_ns = dds::SteadyClockNs();
  dds::ParticipantOptions po;
  po.domain_id = o.domain_id;
  po.profile = qos.participant_profile;
  dds::Participant participant(po, log);
  const auto writers = MakeWriters<CommandPubSub>(participant, topics.command,
                                                  WriterOptionsOf(qos, layout, instances));
  Progress progress(lanes, static_cast<std::uint64_t>(o.warmup),
                    static_cast<std::uint64_t>(o.warmup + o.cycles - 1));
  std::atomic<unsigned long long> answered{0};
  std::vector<std::unique_ptr<dds::Reader<StatePubSub>>> readers;
  for (std::size_t r = 0; r < topics.state.size(); ++r) {
    dds::ReaderOptions ro = ReaderOptionsOf(qos, layout, instances);
    ro.loans = o.loans;
    ro.on_sample = [&, r](const void* sample, std::uint64_t /*source*/) {
      const State& s = *static_cast<const State*>(sample);
      progress.OnState(s.sequence());
      const std::size_t lane = keyed ? IndexOf(ids, s.lane_id()) : r;
      if (lane >= lanes) return;
      const auto fill = [&s](Command& c) {
        c.answers_sequence(s.sequence());
        c.lane_id(s.lane_id());
        c.torque_nm(-40.0 * s.measured_position_rad());
        c.source_stamp_ns(dds::SteadyClockNs());
      };
      if (o.loans) {
        writers[keyed ? 0 : lane]->WriteLoaned(fill);
      } else {
        Command c;
        fill(c);
        writers[keyed ? 0 : lane]->Write(c);
      }
      answered.fetch_add(1, std::memory_order_relaxed);
      progress.OnAnswered(lane, s.sequence());
    };
    readers.push_back(std::make_unique<dds::Reader<StatePubSub>>(participant, topics.state[r], ro));
  }
  const std::int64_t matched_ns =
      WaitForMatch([&] { return AllMatched(writers, readers); }, o.timeout_s, "controller");
  if (!progress.WaitDone(std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1e3)))) {
    throw std::runtime_error("controller: the last cycle was not answered within " +
                             std::to_string(o.timeout_s) + " s");
  }
  // The last answers reach the joint before this participant goes.
  for (auto& w : writers)
    w->entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  readers.clear();  // no callback runs past this point
  return {{"role", "controller"},
          {"unloaned_writes", UnloanedWrites(writers)},
          {"layout", o.layout},
          {"lanes", o.lanes},
          {"discovery_ms", MillisSince(o.spawned_ns, matched_ns)},
          {"discovery_from_participant_ms", MillisSince(participant_ns, matched_ns)},
          {"cpu_s", progress.cpu_s()},
          {"cpu_total_s", ProcessCpuSeconds()},
          {"answered", answered.load()}};
}

int RunPeer(const PeerOptions& o, spdlog::logger& log) {
  ApplyRealtimePriority(o.rt_priority, log);
  const dds::NodeQos qos = dds::LoadNodeQos(o.qos_file, o.profile, true, true);
  const std::shared_ptr<spdlog::logger> shared(&log, [](spdlog::logger*) {});
  const bool joint = o.role == "joint";
  nlohmann::json result;
  if (LayoutOf(o.layout) == Layout::kKeyed) {
    using S = bench_wire::KeyedJointStatePubSubType;
    using C = bench_wire::KeyedTorqueCommandPubSubType;
    result = joint ? RunJointPeer<S, C>(o, qos, shared) : RunControllerPeer<S, C>(o, qos, shared);
  } else {
    using S = wire::JointStatePubSubType;
    using C = wire::TorqueCommandPubSubType;
    result = joint ? RunJointPeer<S, C>(o, qos, shared) : RunControllerPeer<S, C>(o, qos, shared);
  }
  WriteFileAtomically(o.out_file, result.dump(2) + "\n");
  return kExitOk;
}

// One run: both peers of `layout`, started together; their two JSON files.
nlohmann::json RunPair(const TopicsOptions& o, Layout layout, int repetition,
                       const std::string& dir, int priority) {
  const std::string self = SelfExecutable();
  const std::string suffix = o.topic_suffix + "_topics_" + std::to_string(getpid()) + "_" +
                             std::to_string(repetition) + "_" +
                             std::to_string(static_cast<int>(layout));
  const auto argv = [&](const std::string& role) {
    return std::vector<std::string>{self,
                                    "--log-level",
                                    "warn",
                                    "bench",
                                    "topics-peer",
                                    "--role",
                                    role,
                                    "--layout",
                                    LayoutName(layout),
                                    "--lanes",
                                    std::to_string(o.lanes),
                                    "--cycles",
                                    std::to_string(o.cycles),
                                    "--warmup",
                                    std::to_string(o.warmup),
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
                                    "--timeout",
                                    std::to_string(o.timeout_s),
                                    "--out",
                                    dir + "/" + role + ".json",
                                    "--spawned-ns",
                                    std::to_string(dds::SteadyClockNs()),
                                    "--loans",
                                    o.loans ? "true" : "false"};
  };
  ProcessGroup group;  // stops both on any failure (and with this process)
  group.Start("controller", argv("controller"), dir + "/controller.log");
  group.Start("joint", argv("joint"), dir + "/joint.log");
  WaitForGroupOrThrow(group, o.timeout_s,
                      std::string("bench topics (") + LayoutName(layout) + ", repetition " +
                          std::to_string(repetition) + ")");
  const auto read = [&](const std::string& role) {
    std::ifstream in(dir + "/" + role + ".json");
    return nlohmann::json::parse(in);
  };
  const nlohmann::json joint = read("joint");
  const nlohmann::json controller = read("controller");
  const double cycles = static_cast<double>(o.cycles);
  const double cpu_joint = joint.at("cpu_s").get<double>();
  const double cpu_controller = controller.at("cpu_s").get<double>();
  return {{"layout", LayoutName(layout)},
          {"repetition", repetition},
          {"discovery_ms", std::max(joint.at("discovery_ms").get<double>(),
                                    controller.at("discovery_ms").get<double>())},
          {"joint_discovery_ms", joint.at("discovery_ms")},
          {"controller_discovery_ms", controller.at("discovery_ms")},
          {"cpu_joint_s", cpu_joint},
          {"cpu_controller_s", cpu_controller},
          {"cpu_per_cycle_us", (cpu_joint + cpu_controller) / cycles * 1e6},
          {"cpu_cores", (cpu_joint + cpu_controller) / joint.at("wall_s").get<double>()},
          {"round_trip_median_us", joint.at("round_trip_median_us")},
          {"round_trip_p99_us", joint.at("round_trip_p99_us")},
          {"round_trip_max_us", joint.at("round_trip_max_us")},
          {"cycles_per_s", cycles / joint.at("wall_s").get<double>()},
          {"resends", joint.at("resends")},
          {"joint", joint},
          {"controller", controller}};
}

// The metrics of the summary: key in a run's JSON, label, unit.
struct Metric {
  const char* key;
  const char* label;
};
constexpr Metric kMetrics[] = {
    {"discovery_ms", "discovery, process start to all endpoints matched [ms]"},
    {"cpu_joint_s", "CPU of the joint process over the measured cycles [s]"},
    {"cpu_controller_s", "CPU of the controller process over the measured cycles [s]"},
    {"cpu_per_cycle_us", "CPU of both per cycle (all lanes) [µs]"},
    {"round_trip_median_us", "cycle round trip, median [µs]"},
    {"round_trip_p99_us", "cycle round trip, p99 [µs]"},
    {"cycles_per_s", "cycles per second"},
};

int RunTopics(const TopicsOptions& o, spdlog::logger& log) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + o.out_dir + "': " + ec.message());
  dds::LoadNodeQos(o.qos_file, o.profile, true, true);  // a bad file fails before anything runs
  const int priority = o.rt_priority >= 0 ? o.rt_priority : (geteuid() == 0 ? 50 : 0);
  log.info(
      "bench topics: {} lanes, {} + {} cycles, {} repetition(s) of per-lane and keyed "
      "(interleaved), profile {} ({}), SCHED_FIFO {}",
      o.lanes, o.warmup, o.cycles, o.repetitions, o.profile, o.qos_file, priority);
  nlohmann::json runs = nlohmann::json::array();
  for (int rep = 1; rep <= o.repetitions; ++rep) {
    for (const Layout layout : kLayouts) {
      const std::string dir = o.out_dir + "/runs/" + std::to_string(rep) + "-" + LayoutName(layout);
      std::filesystem::create_directories(dir, ec);
      if (ec) throw std::runtime_error("cannot create '" + dir + "': " + ec.message());
      runs.push_back(RunPair(o, layout, rep, dir, priority));
      const nlohmann::json& r = runs.back();
      log.info("{} {}: discovery {:.1f} ms, CPU {:.2f} + {:.2f} s, round trip {:.0f} / {:.0f} us",
               rep, LayoutName(layout), r.at("discovery_ms").get<double>(),
               r.at("cpu_joint_s").get<double>(), r.at("cpu_controller_s").get<double>(),
               r.at("round_trip_median_us").get<double>(), r.at("round_trip_p99_us").get<double>());
    }
  }
  nlohmann::json summary = nlohmann::json::object();
  for (const Layout layout : kLayouts) {
    nlohmann::json s = nlohmann::json::object();
    for (const Metric& m : kMetrics) {
      std::vector<double> values;
      for (const nlohmann::json& r : runs) {
        if (r.at("layout") == LayoutName(layout)) values.push_back(r.at(m.key).get<double>());
      }
      s[m.key] = core::Median(values);
    }
    summary[LayoutName(layout)] = s;
  }
  nlohmann::json ratio = nlohmann::json::object();
  nlohmann::json control_ratio = nlohmann::json::object();
  for (const Metric& m : kMetrics) {
    const double per_lane = summary["per-lane"][m.key].get<double>();
    ratio[m.key] = summary["keyed"][m.key].get<double>() / per_lane;
    control_ratio[m.key] = summary["per-lane-no-data-sharing"][m.key].get<double>() / per_lane;
  }
  const nlohmann::json result = {
      {"lanes", o.lanes},
      {"cycles", o.cycles},
      {"warmup", o.warmup},
      {"repetitions", o.repetitions},
      {"qos_file", o.qos_file},
      {"profile", o.profile},
      {"sched_fifo_priority", priority},
      {"loans", o.loans},
      {"median", summary},
      {"ratio_keyed_over_per_lane", ratio},
      {"ratio_per_lane_no_data_sharing_over_per_lane", control_ratio},
      {"runs", runs},
      {"what",
       "two processes (joint, controller), one participant each, lockstep over every lane; "
       "per-lane: a JointState and a TorqueCommand topic per lane; keyed: one topic per kind, "
       "lane_id the key (resource limits sized for the lanes, otherwise the same profile; Fast "
       "DDS 2.9 uses no data-sharing for keyed types, so these samples go over the shared-memory "
       "transport); per-lane-no-data-sharing: the per-lane topics with data-sharing off, the "
       "control for that; "
       "discovery from the starter's clock at process start to all of a process's endpoints "
       "matched (the later of the two); CPU getrusage over the measured cycles; round trip "
       "every lane's state written to every lane's answer in; medians over the repetitions"}};
  WriteFileAtomically(o.out_dir + "/topics.json", result.dump(2) + "\n");

  std::ostringstream md;
  md << "# Per-lane topics against one keyed topic per kind\n\n"
     << o.lanes << " lanes in lockstep, joint and controller processes (one participant each), "
     << o.cycles << " measured cycles after " << o.warmup << ", profile `" << o.profile << "` ("
     << o.qos_file << "), SCHED_FIFO " << priority
     << (o.loans ? ", loaned samples (write and take)" : "") << "; medians of " << o.repetitions
     << " interleaved repetitions.\n\n"
     << "| | per-lane (" << 2 * o.lanes
     << " topics) | keyed (2 topics) | keyed / per-lane | per-lane, data-sharing off | "
        "its ratio to per-lane |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const Metric& m : kMetrics) {
    std::snprintf(line, sizeof(line), "| %s | %.4g | %.4g | %.2f | %.4g | %.2f |\n", m.label,
                  summary["per-lane"][m.key].get<double>(), summary["keyed"][m.key].get<double>(),
                  ratio[m.key].get<double>(),
                  summary["per-lane-no-data-sharing"][m.key].get<double>(),
                  control_ratio[m.key].get<double>());
    md << line;
  }
  md << "\n| repetition | layout | discovery [ms] | CPU joint [s] | CPU controller [s] | "
        "round trip median [µs] | p99 [µs] | resends |\n|---:|---|---:|---:|---:|---:|---:|---:|\n";
  std::ostringstream dat;
  dat << "# repetition layout(0 per-lane, 1 keyed, 2 per-lane-no-data-sharing) discovery_ms "
         "cpu_per_cycle_us "
         "round_trip_median_us round_trip_p99_us\n";
  for (const nlohmann::json& r : runs) {
    std::snprintf(
        line, sizeof(line), "| %d | %s | %.1f | %.3f | %.3f | %.0f | %.0f | %llu |\n",
        r.at("repetition").get<int>(), r.at("layout").get<std::string>().c_str(),
        r.at("discovery_ms").get<double>(), r.at("cpu_joint_s").get<double>(),
        r.at("cpu_controller_s").get<double>(), r.at("round_trip_median_us").get<double>(),
        r.at("round_trip_p99_us").get<double>(), r.at("resends").get<unsigned long long>());
    md << line;
    std::snprintf(line, sizeof(line), "%d %d %.3f %.3f %.1f %.1f\n", r.at("repetition").get<int>(),
                  static_cast<int>(LayoutOf(r.at("layout").get<std::string>())),
                  r.at("discovery_ms").get<double>(), r.at("cpu_per_cycle_us").get<double>(),
                  r.at("round_trip_median_us").get<double>(),
                  r.at("round_trip_p99_us").get<double>());
    dat << line;
  }
  WriteFileAtomically(o.out_dir + "/topics.md", md.str());
  WriteFileAtomically(o.out_dir + "/topics.dat", dat.str());
  std::printf(
      "bench topics (%d lanes, %d cycles, median of %d): discovery %.1f / %.1f ms, CPU per cycle "
      "%.1f / %.1f us, round trip median %.0f / %.0f us, p99 %.0f / %.0f us (per-lane / keyed); "
      "keyed/per-lane %.2f, %.2f, %.2f, %.2f; per-lane without data-sharing: CPU per cycle "
      "%.1f us, round trip median %.0f us, p99 %.0f us -> %s/topics.json\n",
      o.lanes, o.cycles, o.repetitions, summary["per-lane"]["discovery_ms"].get<double>(),
      summary["keyed"]["discovery_ms"].get<double>(),
      summary["per-lane"]["cpu_per_cycle_us"].get<double>(),
      summary["keyed"]["cpu_per_cycle_us"].get<double>(),
      summary["per-lane"]["round_trip_median_us"].get<double>(),
      summary["keyed"]["round_trip_median_us"].get<double>(),
      summary["per-lane"]["round_trip_p99_us"].get<double>(),
      summary["keyed"]["round_trip_p99_us"].get<double>(), ratio["discovery_ms"].get<double>(),
      ratio["cpu_per_cycle_us"].get<double>(), ratio["round_trip_median_us"].get<double>(),
      ratio["round_trip_p99_us"].get<double>(),
      summary["per-lane-no-data-sharing"]["cpu_per_cycle_us"].get<double>(),
      summary["per-lane-no-data-sharing"]["round_trip_median_us"].get<double>(),
      summary["per-lane-no-data-sharing"]["round_trip_p99_us"].get<double>(), o.out_dir.c_str());
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace

void AddBenchTopicsCommands(CLI::App* bench, SubcommandList& list) {
  auto o = std::make_shared<TopicsOptions>();
  o->qos_file = DefaultConfigDir() + "/qos/control_loop.xml";
  CLI::App* topics = bench->add_subcommand(
      "topics",
      "Per-lane topics against one keyed topic per kind (the lane as the key): N lanes in\n"
      "lockstep between a joint and a controller process, the layouts interleaved (and\n"
      "per-lane with data-sharing off, the control: Fast DDS uses none for keyed types);\n"
      "writes DIR/topics.json, topics.md and topics.dat (discovery time, CPU of each\n"
      "process, cycle round trip; medians and the ratio keyed / per-lane).\n"
      "Example:\n"
      "  stiction bench topics --out out/bench-topics --lanes 16 --repetitions 5");
  topics->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  topics->add_option("--lanes", o->lanes, "lanes")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  topics->add_option("--cycles", o->cycles, "measured lockstep cycles per run")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  topics->add_option("--warmup", o->warmup, "cycles before the measured ones")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  topics->add_option("--repetitions", o->repetitions, "runs of each layout (interleaved)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  topics->add_option("--domain", o->domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  topics->add_option("--topic-suffix", o->topic_suffix, "appended to every topic name (tests)");
  topics->add_option("--qos", o->qos_file, "Fast DDS XML profile file")->capture_default_str();
  topics->add_option("--profile", o->profile, "profile NAME of both processes")
      ->capture_default_str();
  topics
      ->add_option("--rt-priority", o->rt_priority,
                   "SCHED_FIFO priority of both processes (0: none; default 50 as root)")
      ->check(CLI::Range(0, 99));
  topics->add_flag("--loans", o->loans,
                   "both processes write every sample through DataWriter::loan_sample (filled "
                   "in place) and take them as loans (return_loan after the callback)");
  topics->add_option("--timeout", o->timeout_s, "bound on each run [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  list.push_back({topics, [o](spdlog::logger& log) { return RunTopics(*o, log); }});

  auto p = std::make_shared<PeerOptions>();
  CLI::App* peer = bench->add_subcommand("topics-peer", "one side of `stiction bench topics`");
  peer->group("");  // started by `bench topics`, not listed in the help
  peer->add_option("--role", p->role)->check(CLI::IsMember({"joint", "controller"}))->required();
  peer->add_option("--layout", p->layout)
      ->check(CLI::IsMember({"per-lane", "keyed", "per-lane-no-data-sharing"}))
      ->required();
  peer->add_option("--lanes", p->lanes)->check(CLI::Range(1, 256));
  peer->add_option("--cycles", p->cycles)->check(CLI::Range(1, 10000000));
  peer->add_option("--warmup", p->warmup)->check(CLI::Range(0, 10000000));
  peer->add_option("--domain", p->domain_id)->check(CLI::Range(0, 232));
  peer->add_option("--topic-suffix", p->topic_suffix);
  peer->add_option("--qos", p->qos_file)->required();
  peer->add_option("--profile", p->profile);
  peer->add_option("--rt-priority", p->rt_priority)->check(CLI::Range(0, 99));
  peer->add_option("--timeout", p->timeout_s)->check(PositiveNumber());
  peer->add_option("--loans", p->loans);
  peer->add_option("--out", p->out_file)->required();
  peer->add_option("--spawned-ns", p->spawned_ns)->required();
  list.push_back({peer, [p](spdlog::logger& log) { return RunPeer(*p, log); }});
}

}  // namespace stiction::cli
