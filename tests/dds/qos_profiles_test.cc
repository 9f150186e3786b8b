#include "stiction/dds/qos_profiles.h"

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "stiction/dds/error.h"

namespace stiction::dds {
namespace {

const std::string kQosDir = STICTION_QOS_DIR;
const std::string kDataDir = STICTION_DDS_TEST_DATA_DIR;

// Returns the DdsError message of `f()`, or fails the test if none is thrown.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const DdsError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DdsError thrown";
  return {};
}

TEST(LoadQosProfiles, MissingFileIsNamed) {
  const std::string path = kDataDir + "/does_not_exist.xml";
  const std::string message = ErrorOf([&] { LoadQosProfiles(path); });
  EXPECT_EQ(message, "QoS profile file '" + path + "' does not exist");
}

TEST(LoadQosProfiles, DirectoryIsRejected) {
  const std::string message = ErrorOf([&] { LoadQosProfiles(kDataDir); });
  EXPECT_EQ(message, "QoS profile file '" + kDataDir + "' is not a regular file");
}

TEST(LoadQosProfiles, EmptyFileIsRejected) {
  const std::string path =
      ::testing::TempDir() + "stiction_empty_" + std::to_string(getpid()) + ".xml";
  { std::ofstream(path).flush(); }
  const std::string message = ErrorOf([&] { LoadQosProfiles(path); });
  std::remove(path.c_str());
  EXPECT_EQ(message, "QoS profile file '" + path + "' is empty");
}

TEST(LoadQosProfiles, UnreadableFileIsNamed) {
  if (geteuid() == 0) {
    GTEST_SKIP() << "root reads any file";
  }
  const std::string path =
      ::testing::TempDir() + "stiction_unreadable_" + std::to_string(getpid()) + ".xml";
  { std::ofstream(path) << "<dds/>"; }
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  const std::string message = ErrorOf([&] { LoadQosProfiles(path); });
  std::remove(path.c_str());
  EXPECT_EQ(message, "QoS profile file '" + path + "' cannot be read (permission denied?)");
}

TEST(LoadQosProfiles, MalformedXmlIsNamed) {
  const std::string path = kDataDir + "/malformed.xml";
  const std::string message = ErrorOf([&] { LoadQosProfiles(path); });
  EXPECT_EQ(message.rfind("QoS profile file '" + path + "' was rejected by Fast DDS", 0), 0u)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "message must be one line";
}

TEST(LoadQosProfiles, ShippedProfilesLoadAndAreFound) {
  const std::string control_loop = kQosDir + "/control_loop.xml";
  const std::string recorder = kQosDir + "/recorder.xml";
  const std::string udp_only = kQosDir + "/udp_only.xml";
  ASSERT_NO_THROW(LoadQosProfiles(control_loop));
  ASSERT_NO_THROW(LoadQosProfiles(recorder));
  ASSERT_NO_THROW(LoadQosProfiles(udp_only));
  ASSERT_NO_THROW(LoadQosProfiles(control_loop)) << "loading twice is harmless";

  EXPECT_NO_THROW(
      RequireQosProfile(ProfileKind::kParticipant, "control_loop_participant", control_loop));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kDataWriter, "control_loop_writer", control_loop));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kDataReader, "control_loop_reader", control_loop));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kDataReader, "recorder_reader", recorder));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kParticipant, "udp_only_participant", udp_only));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kDataWriter, "udp_only_writer", udp_only));
  EXPECT_NO_THROW(RequireQosProfile(ProfileKind::kDataReader, "udp_only_reader", udp_only));
}

TEST(LoadQosProfiles, ControlLoopLimitsIntraprocessToUserData) {
  // The workaround for the Fast DDS 2.9.1 WLP deadlock between participants
  // of one process (see control_loop.xml) must actually be applied.
  ASSERT_NO_THROW(LoadQosProfiles(kQosDir + "/control_loop.xml"));
  EXPECT_EQ(
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings().intraprocess_delivery,
      eprosima::fastrtps::INTRAPROCESS_USER_DATA_ONLY);
}

// The rule for every control-loop profile (not the ros2_* ones, which follow
// ROS 2's QoS): no deadline, offered or requested, so that no write and no
// reception restarts a deadline timer (and wakes the event thread), and so
// that any two loop profiles still match; a 50 ms automatic liveliness lease,
// which with the joint's command timeout is what detects a lost peer.
TEST(LoopProfiles, NoDeadlineAndA50MsLivelinessLease) {
  namespace xml = eprosima::fastrtps::xmlparser;
  const eprosima::fastrtps::Duration_t lease(0, 50'000'000);
  const struct {
    const char* file;
    std::vector<const char*> writers;
    std::vector<const char*> readers;
  } files[] = {
      {"control_loop.xml", {"control_loop_writer"}, {"control_loop_reader"}},
      {"control_loop_best_effort.xml",
       {"control_loop_best_effort_writer"},
       {"control_loop_best_effort_reader"}},
      {"udp_only.xml", {"udp_only_writer"}, {"udp_only_reader"}},
      {"discovery_client.xml", {"discovery_client_writer"}, {"discovery_client_reader"}},
      {"secure.xml",
       {"secure_joint_writer", "secure_controller_writer"},
       {"secure_joint_reader", "secure_controller_reader"}},
      {"identification.xml", {"identification_writer"}, {"identification_reader"}},
  };
  for (const auto& f : files) {
    ASSERT_NO_THROW(LoadQosProfiles(kQosDir + "/" + f.file)) << f.file;
    for (const char* name : f.writers) {
      eprosima::fastrtps::PublisherAttributes a;
      ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(name, a), xml::XMLP_ret::XML_OK)
          << name;
      EXPECT_EQ(a.qos.m_deadline.period, eprosima::fastrtps::c_TimeInfinite) << name;
      EXPECT_EQ(a.qos.m_liveliness.kind, eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS) << name;
      EXPECT_EQ(a.qos.m_liveliness.lease_duration, lease) << name;
    }
    for (const char* name : f.readers) {
      eprosima::fastrtps::SubscriberAttributes a;
      ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(name, a), xml::XMLP_ret::XML_OK)
          << name;
      EXPECT_EQ(a.qos.m_deadline.period, eprosima::fastrtps::c_TimeInfinite) << name;
      EXPECT_EQ(a.qos.m_liveliness.lease_duration, lease) << name;
    }
  }
}

TEST(RequireQosProfile, UnknownProfileIsNamedWithFile) {
  const std::string path = kQosDir + "/control_loop.xml";
  ASSERT_NO_THROW(LoadQosProfiles(path));
  EXPECT_EQ(ErrorOf([&] {
              RequireQosProfile(ProfileKind::kParticipant, "control_lop_participant", path);
            }),
            "unknown QoS profile 'control_lop_participant' in " + path +
                " (no <participant profile_name=\"control_lop_participant\"> loaded)");
}

TEST(RequireQosProfile, ProfileOfAnotherKindIsUnknown) {
  const std::string path = kQosDir + "/control_loop.xml";
  ASSERT_NO_THROW(LoadQosProfiles(path));
  const std::string message =
      ErrorOf([&] { RequireQosProfile(ProfileKind::kDataWriter, "control_loop_reader", path); });
  EXPECT_EQ(message.rfind("unknown QoS profile 'control_loop_reader' in " + path, 0), 0u)
      << message;
}

}  // namespace
}  // namespace stiction::dds
