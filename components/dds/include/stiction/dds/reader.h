#pragma once

#include <fastrtps/types/TypesBase.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <string>
#include <thread>

#include "stiction/dds/endpoint_status.h"
#include "stiction/dds/error.h"
#include "stiction/dds/latest_box.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/writer.h"  // SizeForInstances

namespace stiction::dds {

/// How a Reader hands samples to its owner.
enum class ReceiveMode {
  /// The owner polls with TakeNext(), typically after Waiter::Wait() reported
  /// data (every sample is seen, in order: lockstep, recorder).
  kPoll,
  /// The listener takes every sample as it arrives and keeps the newest in
  /// latest(); the owner reads the box (real-time loop: newest command only).
  kLatestBox,
  /// The listener hands every sample to ReaderOptions::on_sample on the Fast
  /// DDS delivery thread (lowest latency: no hand-off to another thread). The
  /// callback must be quick and must not block for long; it may write.
  kCallback,
};

/// How to create a Reader.
struct ReaderOptions {
  /// Name of a loaded <data_reader> profile; empty selects the subscriber's
  /// default DataReader QoS.
  std::string profile;
  ReceiveMode mode{ReceiveMode::kPoll};
  /// Optional hook for status events (see EndpointEventHook).
  EndpointEventHook on_event;
  /// kCallback mode: called for each valid sample, in order, on the delivery
  /// thread, with the SourceId() of the writer that sent it.
  std::function<void(const void* sample, std::uint64_t source_id)> on_sample;
  /// kCallback mode, instead of on_sample: called with the sample and its
  /// SampleInfo (source timestamp, writer); after each batch the reader's
  /// data_condition() triggers, so a Waiter wakes once the callback has
  /// stored what it needs (a loop that polls its own box).
  std::function<void(const void* sample, const eprosima::fastdds::dds::SampleInfo& info)>
      on_sample_info;
  /// > 0: a keyed topic carrying this many instances (see
  /// WriterOptions::max_instances and SizeForInstances in writer.h).
  std::int32_t max_instances{0};
  /// true: the profile's QoS with data-sharing off (see WriterOptions).
  bool data_sharing_off{false};
  /// kCallback mode with on_sample: take the samples as loans
  /// (DataReader::take into a LoanableSequence, return_loan after the
  /// callbacks), so a data-sharing sample is read in the writer's pool instead
  /// of being copied out of it. `stiction bench topics --loans` measures it.
  bool loans{false};
};

/// A 64-bit identity of the writer that sent a sample (FNV-1a of its
/// publication handle, the writer's GUID): a restarted peer has a new one.
/// Never 0 for a valid handle.
inline std::uint64_t SourceId(const eprosima::fastdds::dds::SampleInfo& info) noexcept {
  std::uint64_t hash = 14695981039346656037ULL;
  for (std::size_t i = 0; i < 16; ++i) {  // the 16 octets of the GUID
    hash ^= static_cast<std::uint8_t>(info.publication_handle.value[i]);
    hash *= 1099511628211ULL;
  }
  return hash == 0 ? 1 : hash;
}

/// Reader listener that, on top of the status counters, takes each new valid
/// sample into a LatestBox and triggers a GuardCondition (so a Waiter can wake
/// on it).
template <typename Sample>
class LatestSampleListener : public ReaderStatusListener {
 public:
  using ReaderStatusListener::ReaderStatusListener;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    if (loans_ && on_sample_) {
      TakeLoans(*reader);
      return;
    }
    Sample sample;  // on this thread's stack: callbacks may come from several threads
    eprosima::fastdds::dds::SampleInfo info;
    bool got_any = false;
    while (reader->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (on_sample_info_) {
          on_sample_info_(&sample, info);
          counters_.samples_received.fetch_add(1);
          got_any = true;
          continue;
        }
        if (on_sample_) {
          on_sample_(&sample, SourceId(info));
          counters_.samples_received.fetch_add(1);
          continue;
        }
        box_.Set(sample);
        counters_.samples_received.fetch_add(1);
        got_any = true;
      }
    }
    if (got_any) {
      new_sample_.set_trigger_value(true);
    }
  }

  LatestBox<Sample>& box() noexcept { return box_; }
  void set_on_sample(std::function<void(const void*, std::uint64_t)> f) {
    on_sample_ = std::move(f);
  }
  void set_on_sample_info(
      std::function<void(const void*, const eprosima::fastdds::dds::SampleInfo&)> f) {
    on_sample_info_ = std::move(f);
  }
  bool signals() const noexcept { return static_cast<bool>(on_sample_info_); }
  void set_loans(bool loans) noexcept { loans_ = loans; }
  eprosima::fastdds::dds::GuardCondition& new_sample_condition() noexcept { return new_sample_; }

 private:
  LatestBox<Sample> box_;
  std::function<void(const void*, std::uint64_t)> on_sample_;  // kCallback mode
  std::function<void(const void*, const eprosima::fastdds::dds::SampleInfo&)> on_sample_info_;
  eprosima::fastdds::dds::GuardCondition new_sample_;
  bool loans_{false};

  // kCallback with loans: every available sample, in order, without a copy.
  void TakeLoans(eprosima::fastdds::dds::DataReader& reader) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::LoanableSequence<Sample> data;
    fdds::SampleInfoSeq infos;
    while (reader.take(data, infos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;
        on_sample_(&data[i], SourceId(infos[i]));
        counters_.samples_received.fetch_add(1);
      }
      reader.return_loan(data, infos);
    }
  }
};

/// RAII typed DataReader for the fastddsgen type `PubSubType` on the topic
/// `topic_name`. See ReceiveMode for the two ways of receiving.
///
/// Destroy it before its Participant, and after any Waiter it is attached to.
/// Throws DdsError from the constructor if the profile is unknown or the
/// reader cannot be created.
template <typename PubSubType>
class Reader {
 public:
  using Sample = typename PubSubType::type;

  Reader(Participant& participant, const std::string& topic_name, ReaderOptions options = {})
      : participant_(participant),
        mode_(options.mode),
        listener_(topic_name, participant.logger(), std::move(options.on_event)) {
    if (mode_ == ReceiveMode::kCallback) {
      listener_.set_on_sample(std::move(options.on_sample));
      listener_.set_on_sample_info(std::move(options.on_sample_info));
      listener_.set_loans(options.loans);
    }
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic& topic = participant_.AcquireTopic(topic_name, fdds::TypeSupport(new PubSubType()));
    topic_ = &topic;
    fdds::StatusMask mask =
        fdds::StatusMask::requested_incompatible_qos()
        << fdds::StatusMask::requested_deadline_missed() << fdds::StatusMask::liveliness_changed()
        << fdds::StatusMask::subscription_matched() << fdds::StatusMask::sample_lost();
    if (mode_ != ReceiveMode::kPoll) {
      mask << fdds::StatusMask::data_available();
    }
    fdds::Subscriber& subscriber = participant_.subscriber();
    if (options.profile.empty()) {
      reader_ =
          subscriber.create_datareader(&topic, fdds::DATAREADER_QOS_DEFAULT, &listener_, mask);
    } else {
      fdds::DataReaderQos qos;
      if (subscriber.get_datareader_qos_from_profile(options.profile, qos) !=
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        participant_.ReleaseTopic(topic);
        throw DdsError("unknown QoS profile '" + options.profile +
                       "' (no loaded <data_reader> profile of that name) for reader on topic '" +
                       topic_name + "'");
      }
      if (options.max_instances > 0 || options.data_sharing_off) {
        if (options.max_instances > 0) SizeForInstances(qos, options.max_instances);
        if (options.data_sharing_off) qos.data_sharing().off();
        reader_ = subscriber.create_datareader(&topic, qos, &listener_, mask);
      } else {
        reader_ =
            subscriber.create_datareader_with_profile(&topic, options.profile, &listener_, mask);
      }
    }
    if (reader_ == nullptr) {
      participant_.ReleaseTopic(topic);
      throw DdsError("cannot create a DataReader on topic '" + topic_name + "' with profile '" +
                     (options.profile.empty() ? std::string("<default>") : options.profile) +
                     "' (see the Fast DDS log)");
    }
    // The StatusCondition a Waiter attaches to in kPoll mode: only data.
    reader_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }

  ~Reader() {
    // Detach the listener first so no callback runs while the reader goes.
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
    participant_.ReleaseTopic(*topic_);
  }

  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// kPoll mode: takes the oldest unread valid sample into the caller-owned
  /// `out` and returns true; returns false if there is none (invalid samples,
  /// e.g. dispose notifications, are skipped). Never throws; does not
  /// allocate for bounded types. In kLatestBox mode the listener takes the
  /// samples first, so this normally returns false.
  bool TakeNext(Sample& out) noexcept {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        return true;
      }
    }
    return false;
  }

  /// kLatestBox mode: the box the listener fills with the newest sample.
  LatestBox<Sample>& latest() noexcept { return listener_.box(); }

  /// The condition that becomes true when there is something to receive:
  /// the DataReader's StatusCondition (data available) in kPoll mode, the
  /// listener's GuardCondition (box updated) in kLatestBox mode and in
  /// kCallback mode with on_sample_info (after the callback). Attach it to
  /// a Waiter.
  eprosima::fastdds::dds::Condition& data_condition() noexcept {
    if (mode_ == ReceiveMode::kLatestBox || listener_.signals()) {
      return listener_.new_sample_condition();
    }
    return reader_->get_statuscondition();
  }

  /// Current number of matched writers.
  int MatchedWriters() const noexcept { return listener_.counters().matched.load(); }

  /// Waits up to `timeout` until at least `count` writers are matched.
  /// Returns whether they are. For start-up and tests, not the control loop.
  bool WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (MatchedWriters() < count) {
      if (std::chrono::steady_clock::now() >= deadline) {
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  /// Status counters (incompatible QoS, deadline missed, liveliness, ...).
  const EndpointCounters& counters() const noexcept { return listener_.counters(); }

  ReceiveMode mode() const noexcept { return mode_; }

  /// The underlying Fast DDS entity, for what this wrapper does not cover.
  eprosima::fastdds::dds::DataReader& entity() noexcept { return *reader_; }

 private:
  Participant& participant_;
  ReceiveMode mode_;
  LatestSampleListener<Sample> listener_;  // outlives reader_ (deleted in ~Reader)
  eprosima::fastdds::dds::Topic* topic_{nullptr};
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
};

}  // namespace stiction::dds
