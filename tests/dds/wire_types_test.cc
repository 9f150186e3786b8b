// The control-loop wire types must be bounded and plain so Fast DDS can use
// data-sharing and zero-copy. fastddsgen 2.3 answers is_plain() == true for any
// struct of primitives; these tests also check that the claim holds, i.e. the
// in-memory layout is exactly the XCDRv1 (little-endian) serialization.

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <stiction/wire/stictionPubSubTypes.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace stiction::wire {
namespace {

template <typename PubSubType>
class WireType : public ::testing::Test {};

using WireTypes = ::testing::Types<JointStatePubSubType, TorqueCommandPubSubType,
                                   CompensatorDiagnosticsPubSubType>;
// Names the typed tests after the wire type ("WireType/JointState.IsBoundedAndPlain").
struct WireTypeName {
  template <typename PubSubType>
  static std::string GetName(int /*index*/) {
    const std::string name = PubSubType().getName();  // "stiction::wire::JointState"
    return name.substr(name.rfind(':') + 1);          // no ':' (the gtest filter separator)
  }
};
TYPED_TEST_SUITE(WireType, WireTypes, WireTypeName);

// Fills every byte of the sample with a distinct non-zero pattern through its
// (padding-free) memory, so a misplaced field shows up in the comparison.
template <typename Sample>
void FillPattern(Sample& sample) {
  auto* bytes = reinterpret_cast<unsigned char*>(&sample);
  for (std::size_t i = 0; i < sizeof(Sample); ++i) {
    bytes[i] = static_cast<unsigned char>(i * 7 + 1);
  }
}

TYPED_TEST(WireType, IsBoundedAndPlain) {
  TypeParam type;
  EXPECT_TRUE(type.is_bounded());
  EXPECT_TRUE(type.is_plain());
  EXPECT_FALSE(type.m_isGetKeyDefined) << "wire types are keyless (one instance per topic)";
}

TYPED_TEST(WireType, SizeEqualsMaxSerializedSize) {
  using Sample = typename TypeParam::type;
  // No padding anywhere: the plain layout and the CDR stream coincide.
  EXPECT_EQ(sizeof(Sample), Sample::getMaxCdrSerializedSize());
  TypeParam type;
  // +4: the CDR encapsulation header in front of the payload.
  EXPECT_EQ(type.m_typeSize, sizeof(Sample) + 4);
}

TYPED_TEST(WireType, SerializationIsTheMemoryImage) {
  using Sample = typename TypeParam::type;
  Sample sample;
  FillPattern(sample);
  TypeParam type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&sample, &payload));
  ASSERT_EQ(payload.length, sizeof(Sample) + 4);
  EXPECT_EQ(std::memcmp(payload.data + 4, &sample, sizeof(Sample)), 0);

  Sample back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_TRUE(back == sample);
}

TEST(WireTypes, FieldsUseDocumentedNames) {
  JointState state;
  state.sequence(3);
  state.fault_flags(kFaultSafeState | kFaultTorqueSaturated);
  EXPECT_EQ(state.sequence(), 3u);
  EXPECT_EQ(state.fault_flags(), 0x3u);
  TorqueCommand command;
  command.answers_sequence(3);
  command.torque_nm(0.5);
  EXPECT_EQ(command.answers_sequence(), 3u);
  EXPECT_EQ(command.planned_periods(), 0u);  // no plan unless one is set: the joint holds
}

}  // namespace
}  // namespace stiction::wire
