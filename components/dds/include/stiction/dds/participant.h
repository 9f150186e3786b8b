#pragma once

#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace spdlog {
class logger;
}

namespace stiction::dds {

/// How to create a Participant.
struct ParticipantOptions {
  /// DDS domain id, 0..232 (the default RTPS port mapping; larger ids are
  /// refused with DdsError, since Fast DDS 2.9 would exit() the process).
  std::uint32_t domain_id{0};
  /// Name of a loaded <participant> profile (see LoadQosProfiles); empty
  /// selects the factory's default participant QoS.
  std::string profile;
  /// DDS partition set on the Publisher and Subscriber, e.g. "lane_srwnn",
  /// so that comparison lanes sharing topic names never match each other.
  /// Empty keeps the default partition.
  std::string partition;
  /// Fault injection: > 0 replaces the profile's transports by Fast DDS's test
  /// UDPv4 transport (test_UDPv4TransportDescriptor) dropping this percentage
  /// of the user DATA messages it sends (discovery is never dropped). Shared
  /// memory and data-sharing bypass it, so use it with a profile without
  /// data-sharing (udp_only.xml). The drop decision is made in the
  /// transport's DATA filter hook so that it can be counted (InjectedLoss).
  std::uint8_t drop_data_percent{0};
};

/// What the lossy test transport of a Participant did (drop_data_percent > 0):
/// user DATA messages it was asked to send (including reliable repairs and
/// liveliness assertions) and how many of them it dropped.
struct InjectedLoss {
  std::uint64_t data_messages{0};
  std::uint64_t dropped_messages{0};
};

/// RAII owner of one DomainParticipant with one Publisher and one Subscriber.
///
/// Writers and Readers are created on it (see writer.h, reader.h) and must be
/// destroyed before it. The destructor calls delete_contained_entities() and
/// then deletes the participant. A constructor that fails part-way deletes
/// what it created and throws DdsError, so nothing leaks.
///
/// Not copyable or movable: Fast DDS entities and listeners refer back to it.
class Participant {
 public:
  /// Throws DdsError if the domain id is out of range, the profile is unknown
  /// or an entity cannot be created. `logger` must not be null; it is shared with the endpoints.
  Participant(const ParticipantOptions& options, std::shared_ptr<spdlog::logger> logger);
  ~Participant();

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) = delete;
  Participant& operator=(Participant&&) = delete;

  eprosima::fastdds::dds::DomainParticipant& participant() noexcept { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() noexcept { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() noexcept { return *subscriber_; }
  const std::shared_ptr<spdlog::logger>& logger() const noexcept { return logger_; }
  std::uint32_t domain_id() const noexcept { return domain_id_; }
  const std::string& partition() const noexcept { return partition_; }
  /// Counts of the injected loss so far (zeros without drop_data_percent).
  InjectedLoss injected_loss() const noexcept;

  /// Registers `type` (once per type name) and returns the topic `topic_name`
  /// of that type, creating it on first use. Topics are reference-counted so
  /// several Writers/Readers of one participant share one topic; pair every
  /// call with ReleaseTopic(). Used by Writer and Reader.
  ///
  /// Throws DdsError if the topic exists with another type or creation fails.
  eprosima::fastdds::dds::Topic& AcquireTopic(const std::string& topic_name,
                                              const eprosima::fastdds::dds::TypeSupport& type);

  /// Drops one reference taken by AcquireTopic(); deletes the topic with the
  /// last one.
  void ReleaseTopic(eprosima::fastdds::dds::Topic& topic) noexcept;

 private:
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic{nullptr};
    int references{0};
  };

  // Creates publisher_ and subscriber_ with the partition; throws DdsError.
  void CreatePublisherAndSubscriber();

  // Deletes everything created so far; used by the destructor and by a
  // failing constructor.
  void DestroyAll() noexcept;

  // Shared with the transport's filter, which Fast DDS copies and may call
  // from several of its threads.
  struct LossCounter;
  std::shared_ptr<LossCounter> loss_;

  std::shared_ptr<spdlog::logger> logger_;
  std::uint32_t domain_id_{0};
  std::string partition_;
  eprosima::fastdds::dds::DomainParticipant* participant_{nullptr};
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  std::mutex topics_mutex_;
  std::map<std::string, TopicEntry> topics_;  // by topic name
};

}  // namespace stiction::dds
