#include "stiction/dds/participant.h"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/types/TypesBase.h>
#include <spdlog/logger.h>

#include <atomic>
#include <cassert>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <random>
#include <utility>

#include "stiction/dds/error.h"

namespace stiction::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// A well-mixed 64-bit hash of x (SplitMix64's finaliser).
std::uint64_t SplitMix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

struct Participant::LossCounter {
  std::uint64_t seed{0};
  std::atomic<std::uint64_t> data_messages{0};
  std::atomic<std::uint64_t> dropped_messages{0};
};

InjectedLoss Participant::injected_loss() const noexcept {
  InjectedLoss loss;
  if (loss_ != nullptr) {
    loss.data_messages = loss_->data_messages.load(std::memory_order_relaxed);
    loss.dropped_messages = loss_->dropped_messages.load(std::memory_order_relaxed);
  }
  return loss;
}

Participant::Participant(const ParticipantOptions& options, std::shared_ptr<spdlog::logger> logger)
    : logger_(std::move(logger)), domain_id_(options.domain_id), partition_(options.partition) {
  assert(logger_ != nullptr);
  // Fast DDS 2.9 does not fail on a too-large domain id: computing its ports
  // it logs an error and calls exit(). Refuse it here instead.
  constexpr std::uint32_t kMaxDomainId = 232;  // default RTPS port mapping
  if (options.domain_id > kMaxDomainId) {
    throw DdsError("DDS domain id " + std::to_string(options.domain_id) + " is out of range 0.." +
                   std::to_string(kMaxDomainId));
  }
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string profile_label = options.profile.empty() ? "<default>" : options.profile;

  if (options.drop_data_percent > 0) {
    fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
    if (!options.profile.empty() && factory->get_participant_qos_from_profile(
                                        options.profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("unknown QoS profile '" + options.profile +
                     "' (no loaded <participant> profile of that name)");
    }
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    // The transport's own percentage (dropDataMessagesPercentage) keeps no
    // count; its DATA filter hook sees the same messages, so the decision is
    // made there, counted, from a per-participant seeded hash of the message
    // index (thread-safe: Fast DDS sends from several threads).
    loss_ = std::make_shared<LossCounter>();
    loss_->seed = std::random_device{}();
    lossy->dropDataMessagesPercentage = 0;
    lossy->drop_data_messages_filter_ = [loss = loss_, percent = options.drop_data_percent](
                                            eprosima::fastrtps::rtps::CDRMessage_t&) {
      const std::uint64_t n = loss->data_messages.fetch_add(1, std::memory_order_relaxed);
      const bool drop = SplitMix64(n ^ loss->seed) % 100 < percent;
      if (drop) loss->dropped_messages.fetch_add(1, std::memory_order_relaxed);
      return drop;
    };
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(lossy);
    participant_ =
        factory->create_participant(options.domain_id, qos, nullptr, fdds::StatusMask::none());
    if (participant_ != nullptr) {
      logger_->warn("fault injection: UDPv4 test transport dropping {} % of DATA messages",
                    static_cast<int>(options.drop_data_percent));
    }
  } else if (options.profile.empty()) {
    participant_ = factory->create_participant(options.domain_id, fdds::PARTICIPANT_QOS_DEFAULT,
                                               nullptr, fdds::StatusMask::none());
  } else {
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw DdsError("unknown QoS profile '" + options.profile +
                     "' (no loaded <participant> profile of that name)");
    }
    participant_ = factory->create_participant_with_profile(options.domain_id, options.profile,
                                                            nullptr, fdds::StatusMask::none());
  }
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DomainParticipant on domain " +
                   std::to_string(options.domain_id) + " with profile '" + profile_label +
                   "' (see the Fast DDS log)");
  }

  try {
    CreatePublisherAndSubscriber();
  } catch (...) {
    DestroyAll();  // never leak the participant on a failed create_*
    throw;
  }
  logger_->debug("DDS participant created: domain {}, profile '{}', partition '{}'", domain_id_,
                 profile_label, partition_);
}

void Participant::CreatePublisherAndSubscriber() {
  fdds::PublisherQos publisher_qos = participant_->get_default_publisher_qos();
  fdds::SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
  if (!partition_.empty()) {
    publisher_qos.partition().push_back(partition_.c_str());
    subscriber_qos.partition().push_back(partition_.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos, nullptr, fdds::StatusMask::none());
  if (publisher_ != nullptr) {
    subscriber_ =
        participant_->create_subscriber(subscriber_qos, nullptr, fdds::StatusMask::none());
  }
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("cannot create the Publisher/Subscriber of the participant on domain " +
                   std::to_string(domain_id_) + " (partition '" + partition_ +
                   "'; see the Fast DDS log)");
  }
}

Participant::~Participant() {
  // Every Writer/Reader holds a topic reference; one left means an endpoint
  // outlives its participant, which would leave it with a dangling entity.
  assert(topics_.empty() && "destroy Writers/Readers before their Participant");
  DestroyAll();
}

void Participant::DestroyAll() noexcept {
  if (participant_ == nullptr) {
    return;
  }
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    logger_->error("DDS participant on domain {}: delete_contained_entities failed", domain_id_);
  }
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode_t::RETCODE_OK) {
    logger_->error("DDS participant on domain {}: delete_participant failed", domain_id_);
  }
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

fdds::Topic& Participant::AcquireTopic(const std::string& topic_name,
                                       const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  const std::string type_name = type.get_type_name();
  auto it = topics_.find(topic_name);
  if (it != topics_.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw DdsError("topic '" + topic_name + "' already exists with type '" +
                     it->second.topic->get_type_name() + "', not '" + type_name + "'");
    }
    ++it->second.references;
    return *it->second.topic;
  }
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type '" + type_name + "' for topic '" + topic_name + "'");
    }
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError("cannot create topic '" + topic_name + "' of type '" + type_name +
                   "' (see the Fast DDS log)");
  }
  topics_.emplace(topic_name, TopicEntry{topic, 1});
  return *topic;
}

void Participant::ReleaseTopic(fdds::Topic& topic) noexcept {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(topic.get_name());
  if (it == topics_.end()) {
    return;
  }
  if (--it->second.references == 0) {
    if (participant_->delete_topic(it->second.topic) != ReturnCode_t::RETCODE_OK) {
      logger_->error("DDS participant on domain {}: cannot delete topic '{}'", domain_id_,
                     it->first);
    }
    topics_.erase(it);
  }
}

}  // namespace stiction::dds
