#include "stiction/dds/lane_topics.h"

#include <fastrtps/types/TypesBase.h>

#include <cerrno>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fstream>

#include "stiction/dds/error.h"
#include "stiction/dds/qos_profiles.h"

namespace stiction::dds {

LaneTopics LaneTopicsFor(const std::string& lane, const std::string& suffix) {
  const std::string base = "stiction/" + lane + "/";
  return {base + "joint_state" + suffix, base + "torque_command" + suffix,
          base + "diagnostics" + suffix};
}

std::uint32_t LaneId(const std::string& lane) noexcept {
  std::uint32_t hash = 2166136261u;
  for (const char c : lane) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 16777619u;
  }
  return hash;
}

namespace {

// DDS Security reads its certificates, keys, governance and permissions
// (participant properties dds.sec.*, values "file://PATH") only when the
// participant is created, and then fails with a generic error. Check them
// before anything starts, naming the profile, the property and the path.
void RequireSecurityFiles(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                          const std::string& participant_profile, const std::string& file) {
  const std::string scheme = "file://";
  for (const auto& property : qos.properties().properties()) {
    if (property.name().rfind("dds.sec.", 0) != 0 || property.value().rfind(scheme, 0) != 0) {
      continue;
    }
    const std::string path = property.value().substr(scheme.size());
    std::ifstream probe(path);
    if (!probe.is_open()) {
      throw DdsError("QoS profile " + participant_profile + " in " + file + ": " + property.name() +
                     " = '" + property.value() + "': cannot read '" + path + "' (" +
                     std::strerror(errno) +
                     "; relative paths are from the working directory; make the keys with "
                     "config/security/make-security.sh)");
    }
  }
}

}  // namespace

NodeQos LoadNodeQos(const std::string& file, const std::string& profile, bool needs_writer,
                    bool needs_reader) {
  LoadQosProfiles(file);
  NodeQos qos;
  qos.file = file;
  qos.profile = profile;
  eprosima::fastdds::dds::DomainParticipantQos participant_qos;
  const std::string participant = profile + "_participant";
  if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance()
          ->get_participant_qos_from_profile(participant, participant_qos) ==
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    qos.participant_profile = participant;
    RequireSecurityFiles(participant_qos, participant, file);
  }
  if (needs_writer) {
    qos.writer_profile = profile + "_writer";
    RequireQosProfile(ProfileKind::kDataWriter, qos.writer_profile, file);
  }
  if (needs_reader) {
    qos.reader_profile = profile + "_reader";
    RequireQosProfile(ProfileKind::kDataReader, qos.reader_profile, file);
  }
  return qos;
}

}  // namespace stiction::dds
