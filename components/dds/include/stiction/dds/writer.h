#pragma once

#include <fastrtps/types/TypesBase.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <thread>

#include "stiction/dds/endpoint_status.h"
#include "stiction/dds/error.h"
#include "stiction/dds/participant.h"

namespace stiction::dds {

/// How to create a Writer.
struct WriterOptions {
  /// Name of a loaded <data_writer> profile; empty selects the publisher's
  /// default DataWriter QoS.
  std::string profile;
  /// Optional hook for status events (see EndpointEventHook).
  EndpointEventHook on_event;
  /// > 0: a keyed topic carrying this many instances. The profile's QoS is
  /// taken with its resource limits sized for them (max_instances, and
  /// max_samples = max_instances × the KEEP_LAST depth); Fast DDS's default
  /// of 10 instances would refuse the 11th. 0: the profile as it is.
  std::int32_t max_instances{0};
  /// true: the profile's QoS with data-sharing off, so the transports (shared
  /// memory, UDP) carry the samples (`stiction bench topics` compares the
  /// two). false: the profile as it is.
  bool data_sharing_off{false};
};

/// The resource limits a keyed endpoint of `max_instances` instances needs
/// under the KEEP_LAST QoS `qos` (DataWriterQos or DataReaderQos).
template <typename EndpointQos>
void SizeForInstances(EndpointQos& qos, std::int32_t max_instances) {
  const std::int32_t depth = qos.history().depth > 0 ? qos.history().depth : 1;
  qos.resource_limits().max_instances = max_instances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = max_instances * depth;
}

/// RAII typed DataWriter for the fastddsgen type `PubSubType` (e.g.
/// stiction::wire::JointStatePubSubType) on the topic `topic_name`.
///
/// Destroy it before its Participant. Throws DdsError from the constructor
/// if the profile is unknown or the writer cannot be created.
template <typename PubSubType>
class Writer {
 public:
  using Sample = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, WriterOptions options = {})
      : participant_(participant),
        listener_(topic_name, participant.logger(), std::move(options.on_event)) {
    eprosima::fastdds::dds::Topic& topic = participant_.AcquireTopic(
        topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    topic_ = &topic;
    const eprosima::fastdds::dds::StatusMask mask =
        eprosima::fastdds::dds::StatusMask::offered_incompatible_qos()
        << eprosima::fastdds::dds::StatusMask::offered_deadline_missed()
        << eprosima::fastdds::dds::StatusMask::liveliness_lost()
        << eprosima::fastdds::dds::StatusMask::publication_matched();
    eprosima::fastdds::dds::Publisher& publisher = participant_.publisher();
    if (options.profile.empty()) {
      writer_ = publisher.create_datawriter(&topic, eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT,
                                            &listener_, mask);
    } else {
      eprosima::fastdds::dds::DataWriterQos qos;
      if (publisher.get_datawriter_qos_from_profile(options.profile, qos) !=
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        participant_.ReleaseTopic(topic);
        throw DdsError("unknown QoS profile '" + options.profile +
                       "' (no loaded <data_writer> profile of that name) for writer on topic '" +
                       topic_name + "'");
      }
      if (options.max_instances > 0 || options.data_sharing_off) {
        if (options.max_instances > 0) SizeForInstances(qos, options.max_instances);
        if (options.data_sharing_off) qos.data_sharing().off();
        writer_ = publisher.create_datawriter(&topic, qos, &listener_, mask);
      } else {
        writer_ =
            publisher.create_datawriter_with_profile(&topic, options.profile, &listener_, mask);
      }
    }
    if (writer_ == nullptr) {
      participant_.ReleaseTopic(topic);
      throw DdsError("cannot create a DataWriter on topic '" + topic_name + "' with profile '" +
                     (options.profile.empty() ? std::string("<default>") : options.profile) +
                     "' (see the Fast DDS log)");
    }
  }

  ~Writer() {
    // Detach the listener first so no callback runs while the writer goes.
    writer_->set_listener(nullptr);
    participant_.publisher().delete_datawriter(writer_);
    participant_.ReleaseTopic(*topic_);
  }

  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes `sample`. Returns false if Fast DDS refused it (e.g. a reliable
  /// writer blocked longer than max_blocking_time). Never throws; does not
  /// allocate for bounded types with preallocated history.
  bool Write(const Sample& sample) noexcept {
    // DataWriter::write takes a non-const void* but only reads the sample.
    return writer_->write(const_cast<Sample*>(&sample));
  }

  /// Publishes a sample filled in place in the writer's pool
  /// (DataWriter::loan_sample, then write of the loan): `fill(Sample&)` sets
  /// every field it needs (the loan holds the previous contents of its slot,
  /// or a default-constructed sample). Where no loan is available (a type
  /// that is not plain, an exhausted pool) it fills a local sample and writes
  /// that instead. Returns whether the write was accepted.
  template <typename Fill>
  bool WriteLoaned(Fill&& fill) noexcept {
    void* loan = nullptr;
    if (writer_->loan_sample(loan) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      ++unloaned_writes_;
      Sample local;
      fill(local);
      return Write(local);
    }
    fill(*static_cast<Sample*>(loan));
    if (writer_->write(loan)) return true;
    writer_->discard_loan(loan);
    return false;
  }

  /// WriteLoaned() calls that found no loan and wrote a copy instead.
  std::uint64_t unloaned_writes() const noexcept { return unloaned_writes_; }

  /// Current number of matched readers.
  int MatchedReaders() const noexcept { return listener_.counters().matched.load(); }

  /// Waits up to `timeout` until at least `count` readers are matched.
  /// Returns whether they are. For start-up and tests, not the control loop.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (MatchedReaders() < count) {
      if (std::chrono::steady_clock::now() >= deadline) {
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  /// Status counters (incompatible QoS, deadline missed, liveliness lost, ...).
  const EndpointCounters& counters() const noexcept { return listener_.counters(); }

  /// The underlying Fast DDS entity, for what this wrapper does not cover.
  eprosima::fastdds::dds::DataWriter& entity() noexcept { return *writer_; }

 private:
  Participant& participant_;
  WriterStatusListener listener_;  // outlives writer_ (deleted in ~Writer)
  eprosima::fastdds::dds::Topic* topic_{nullptr};
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
  std::uint64_t unloaned_writes_{0};  // WriteLoaned() without a loan (one writing thread)
};

}  // namespace stiction::dds
