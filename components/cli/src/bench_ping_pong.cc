// `stiction bench ping-pong-peer` (hidden): one side of the bare Fast DDS
// ping/pong of `bench latency --reference fastdds`, the anchor that says what
// Fast DDS 2.9 itself achieves on the loop's QoS. No stiction node code is in
// the loop: a plain fixed-size sample (idl/bench/ping_pong.idl, 64 or 224 B)
// on the same participant/writer/reader profiles as the nodes, received the
// way the nodes receive (dds::Reader kCallback: the listener's
// on_data_available, on Fast DDS's delivery thread).
//
//   ping: writes sample k, its listener gets pong's echo of k, stamps it and
//         writes k+1 from the listener (as the lockstep joint writes the next
//         state from its command listener); the round trip of k is write k ->
//         echo of k in the listener.
//   pong: its listener writes every sample back.
//
// Until the first echo is in, ping writes sample 0 again every 10 ms (see
// RunSide: matching is per direction, a volatile sample before it is lost).
// Both bound themselves (--timeout), pong also exits after the last echo.

#include "stiction/cli/bench_ping_pong.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "stiction/bench_wire/ping_pongPubSubTypes.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/report.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/lane_topics.h"  // NodeQos, LoadNodeQos
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/writer.h"

namespace stiction::cli {

namespace {

struct PingPongOptions {
  std::string role;  // ping | pong
  int size_bytes{64};
  std::uint32_t domain_id{0};
  std::string topic_suffix;
  std::string qos_file;
  std::string profile{"control_loop"};
  int rt_priority{0};
  int cpu{-1};
  long long round_trips{10000};  // measured, after `warmup`
  long long warmup{100};
  double timeout_s{60.0};
  std::string out_file;  // ping: the round trips' figures, pong: its echoes (JSON)
};

template <typename PubSub>
nlohmann::json RunSide(const PingPongOptions& o, const dds::NodeQos& qos,
                       const std::shared_ptr<spdlog::logger>& log) {
  using Sample = typename PubSub::type;
  const bool ping = o.role == "ping";
  const std::string ping_topic = "stiction/bench/ping" + o.topic_suffix;
  const std::string pong_topic = "stiction/bench/pong" + o.topic_suffix;
  const auto total = static_cast<std::size_t>(o.warmup + o.round_trips);
  std::vector<std::int64_t> written_ns(total, 0);   // ping: write k starts
  std::vector<std::int64_t> answered_ns(total, 0);  // ping: echo of k in the listener
  std::atomic<std::size_t> seen{0};
  std::mutex mutex;
  std::condition_variable done;
  std::mutex first_mutex;  // ping: a resend of sample 0 never follows sample 1

  const auto bound = std::chrono::milliseconds(static_cast<long long>(o.timeout_s * 1e3));
  dds::ParticipantOptions po;
  po.domain_id = o.domain_id;
  po.profile = qos.participant_profile;
  dds::Participant participant(po, log);
  dds::WriterOptions wo;
  wo.profile = qos.writer_profile;
  dds::Writer<PubSub> writer(participant, ping ? ping_topic : pong_topic, wo);
  Sample next{};  // ping: touched on the delivery thread only, once started
  dds::ReaderOptions ro;
  ro.profile = qos.reader_profile;
  ro.mode = dds::ReceiveMode::kCallback;
  ro.on_sample = [&](const void* raw, std::uint64_t /*source_id*/) {
    const Sample& in = *static_cast<const Sample*>(raw);
    std::size_t count = 0;
    if (ping) {
      const auto k = static_cast<std::size_t>(in.sequence());
      std::lock_guard<std::mutex> lock(first_mutex);  // uncontended once started
      if (k != seen.load() || k >= total) return;     // an echo of a resent first ping
      answered_ns[k] = dds::SteadyClockNs();
      if (k + 1 < total) {
        next.sequence(k + 1);
        written_ns[k + 1] = dds::SteadyClockNs();
        writer.Write(next);
      }
      count = k + 1;
      seen.store(count);  // under the lock: a resend of 0 sees it
    } else {
      writer.Write(in);
      count = static_cast<std::size_t>(in.sequence()) + 1;  // the last one ends it
      seen.store(count);
    }
    if (count >= total) {
      std::lock_guard<std::mutex> lock(mutex);
      done.notify_all();
    }
  };
  dds::Reader<PubSub> reader(participant, ping ? pong_topic : ping_topic, ro);
  const auto started = std::chrono::steady_clock::now();
  if (ping) {
    // Both directions matched before the first ping: a volatile echo written
    // before pong's writer matched this reader would be lost.
    if (!writer.WaitForReaders(1, bound) || !reader.WaitForWriters(1, bound)) {
      throw std::runtime_error("ping-pong-peer ping: pong not matched within " +
                               std::to_string(o.timeout_s) + " s");
    }
    // Matching is per direction: ping's endpoints can have matched pong's
    // before pong's have matched ping's, and a volatile sample written then
    // is lost (a late-matching volatile reader asks for nothing older). So
    // sample 0 is written again every 10 ms until its echo is in (the warm-up
    // round trips are left out of the figures).
    while (seen.load() == 0 && std::chrono::steady_clock::now() < started + bound) {
      {
        std::lock_guard<std::mutex> lock(first_mutex);
        if (seen.load() != 0) break;
        next.sequence(0);
        written_ns[0] = dds::SteadyClockNs();
        writer.Write(next);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  {
    std::unique_lock<std::mutex> lock(mutex);
    if (!done.wait_until(lock, started + bound, [&] { return seen.load() >= total; })) {
      throw std::runtime_error("ping-pong-peer " + o.role + ": " + std::to_string(seen.load()) +
                               " of " + std::to_string(total) + " round trips within " +
                               std::to_string(o.timeout_s) + " s");
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!ping) return {{"echoed_through", seen.load()}, {"wall_s", wall_s}};
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(o.round_trips));
  for (std::size_t k = static_cast<std::size_t>(o.warmup); k < total; ++k) {
    us.push_back(static_cast<double>(answered_ns[k] - written_ns[k]) * 1e-3);
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double f) {
    return us[static_cast<std::size_t>(f * static_cast<double>(us.size() - 1))];
  };
  return {{"size_bytes", sizeof(Sample)},
          {"round_trips", us.size()},
          {"warmup", o.warmup},
          {"median_us", at(0.5)},
          {"p99_us", at(0.99)},
          {"max_us", us.back()},
          {"wall_s", wall_s}};
}

int RunPingPongPeer(const PingPongOptions& o, spdlog::logger& log) {
  // Before any DDS entity: Fast DDS's threads inherit both.
  ApplyCpu(o.cpu, log);
  ApplyRealtimePriority(o.rt_priority, log);
  const dds::NodeQos qos = dds::LoadNodeQos(o.qos_file, o.profile, true, true);
  const std::shared_ptr<spdlog::logger> shared(&log, [](spdlog::logger*) {});
  const nlohmann::json result = o.size_bytes == 224
                                    ? RunSide<bench_wire::Ping224PubSubType>(o, qos, shared)
                                    : RunSide<bench_wire::Ping64PubSubType>(o, qos, shared);
  if (!o.out_file.empty()) {
    WriteFileAtomically(o.out_file, result.dump(2) + "\n");
  }
  return kExitOk;
}

}  // namespace

void AddBenchPingPongPeer(CLI::App* bench, SubcommandList& list) {
  auto o = std::make_shared<PingPongOptions>();
  CLI::App* peer =
      bench->add_subcommand("ping-pong-peer", "one side of `bench latency --reference fastdds`");
  peer->group("");  // started by `bench latency`, not listed in the help
  peer->add_option("--role", o->role)->check(CLI::IsMember({"ping", "pong"}))->required();
  peer->add_option("--size", o->size_bytes)->check(CLI::IsMember({64, 224}));
  peer->add_option("--domain", o->domain_id)->check(CLI::Range(0, 232));
  peer->add_option("--topic-suffix", o->topic_suffix);
  peer->add_option("--qos", o->qos_file)->required();
  peer->add_option("--profile", o->profile);
  peer->add_option("--rt-priority", o->rt_priority)->check(CLI::Range(0, 99));
  peer->add_option("--cpu", o->cpu)->check(CLI::Range(-1, 1023));
  peer->add_option("--round-trips", o->round_trips)->check(CLI::Range(1LL, 100000000LL));
  peer->add_option("--warmup", o->warmup)->check(CLI::Range(0LL, 1000000LL));
  peer->add_option("--timeout", o->timeout_s)->check(CLI::PositiveNumber);
  peer->add_option("--out", o->out_file);
  list.push_back({peer, [o](spdlog::logger& log) { return RunPingPongPeer(*o, log); }});
}

}  // namespace stiction::cli
