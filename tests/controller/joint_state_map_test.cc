// JointStateMap: a ROS 2 JointState's arrays to the controller's joints, by
// name, with every rejection counted; its time from header.stamp.
#include "stiction/controller/joint_state_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "stiction/core/errors.h"

namespace stiction::controller {
namespace {

using Names = std::vector<std::string>;
using Values = std::vector<double>;
constexpr std::int64_t kMs = 1000000;

TEST(JointStateMap, PicksTheConfiguredJointsByNameInTheConfiguredOrder) {
  JointStateMap map({"elbow", "shoulder"});
  ASSERT_EQ(map.Map({"shoulder", "wrist", "elbow"}, {0.1, 0.2, 0.3}, {}, 5 * kMs),
            JointStateVerdict::kAccepted);
  EXPECT_EQ(map.positions_rad(), (Values{0.3, 0.1}));
  EXPECT_EQ(map.counters().accepted, 1u);
  EXPECT_EQ(map.counters().remaps, 1u);
}

TEST(JointStateMap, ANewNameOrderIsMappedAgain) {
  JointStateMap map({"a", "b"});
  ASSERT_EQ(map.Map({"a", "b"}, {1.0, 2.0}, {0.0, 0.0}, 1 * kMs), JointStateVerdict::kAccepted);
  ASSERT_EQ(map.Map({"a", "b"}, {1.5, 2.5}, {0.0, 0.0}, 2 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.counters().remaps, 1u);  // same order: the cached indices
  ASSERT_EQ(map.Map({"b", "a"}, {2.0, 1.0}, {}, 3 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.positions_rad(), (Values{1.0, 2.0}));
  EXPECT_EQ(map.counters().remaps, 2u);
}

TEST(JointStateMap, AMissingJointIsNamedAndCounted) {
  JointStateMap map({"a", "b"});
  EXPECT_EQ(map.Map({"a", "c"}, {1.0, 2.0}, {}, 1 * kMs), JointStateVerdict::kMissingName);
  EXPECT_EQ(map.offending_joint(), "b");
  // The cached order keeps its verdict.
  EXPECT_EQ(map.Map({"a", "c"}, {1.0, 2.0}, {}, 2 * kMs), JointStateVerdict::kMissingName);
  EXPECT_EQ(map.counters().missing_name, 2u);
  EXPECT_EQ(map.counters().accepted, 0u);
}

TEST(JointStateMap, AJointNamedTwiceIsRejected) {
  JointStateMap map({"a", "b"});
  EXPECT_EQ(map.Map({"a", "b", "a"}, {1.0, 2.0, 3.0}, {}, 1 * kMs),
            JointStateVerdict::kDuplicateName);
  EXPECT_EQ(map.offending_joint(), "a");
  EXPECT_EQ(map.counters().duplicate_name, 1u);
}

TEST(JointStateMap, ArraysOfTheWrongLengthAreRejected) {
  JointStateMap map({"a", "b"});
  EXPECT_EQ(map.Map({"a", "b"}, {1.0}, {}, 1 * kMs), JointStateVerdict::kLengthMismatch);
  EXPECT_EQ(map.Map({"a", "b"}, {1.0, 2.0}, {0.0}, 1 * kMs), JointStateVerdict::kLengthMismatch);
  EXPECT_EQ(map.counters().length_mismatch, 2u);
  // An empty velocity[] is allowed (sensor_msgs/JointState).
  EXPECT_EQ(map.Map({"a", "b"}, {1.0, 2.0}, {}, 1 * kMs), JointStateVerdict::kAccepted);
}

TEST(JointStateMap, ANonFinitePositionOfAConfiguredJointIsRejected) {
  JointStateMap map({"a", "b"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(map.Map({"a", "b"}, {1.0, nan}, {}, 1 * kMs), JointStateVerdict::kNotFinite);
  EXPECT_EQ(map.offending_joint(), "b");
  EXPECT_EQ(map.Map({"a", "b"}, {INFINITY, 0.0}, {}, 2 * kMs), JointStateVerdict::kNotFinite);
  EXPECT_EQ(map.counters().not_finite, 2u);
  EXPECT_EQ(map.positions_rad(), (Values{0.0, 0.0}));  // untouched
  // Another joint's NaN is not this controller's business.
  EXPECT_EQ(map.Map({"a", "b", "c"}, {1.0, 2.0, nan}, {}, 3 * kMs), JointStateVerdict::kAccepted);
}

TEST(JointStateMap, TimeIsTheStampSinceTheFirstAcceptedState) {
  JointStateMap map({"a"});
  const std::int64_t t0 = 1700000000LL * 1000000000LL;  // a robot's system clock
  EXPECT_EQ(map.Map({"a"}, {0.0}, {}, t0 - 5 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.time_s(), 0.0);
  EXPECT_EQ(map.dt_s(), 0.0);
  EXPECT_EQ(map.Map({"a"}, {0.0}, {}, t0 - 3 * kMs), JointStateVerdict::kAccepted);
  EXPECT_NEAR(map.dt_s(), 0.002, 1e-12);  // 500 Hz
  EXPECT_EQ(map.Map({"a"}, {0.0}, {}, t0 + 2 * kMs), JointStateVerdict::kAccepted);
  EXPECT_NEAR(map.dt_s(), 0.005, 1e-12);  // an irregular interval
  EXPECT_NEAR(map.time_s(), 0.007, 1e-12);
}

TEST(JointStateMap, AStampNotAfterThePreviousOneIsRejected) {
  JointStateMap map({"a"});
  EXPECT_EQ(map.Map({"a"}, {0.0}, {}, 10 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.Map({"a"}, {1.0}, {}, 10 * kMs), JointStateVerdict::kStampNotIncreasing);
  EXPECT_EQ(map.Map({"a"}, {1.0}, {}, 9 * kMs), JointStateVerdict::kStampNotIncreasing);
  EXPECT_EQ(map.counters().stamp_not_increasing, 2u);
  EXPECT_EQ(map.positions_rad(), (Values{0.0}));
  EXPECT_EQ(map.counters().rejected(), 2u);
}

// A robot restarted (or a simulation clock started again): its stamps jump
// back by far more than any reordering. The time origin moves to the new
// first stamp and the run id changes, so the lanes start a new run.
TEST(JointStateMap, AClockThatGoesBackHalfASecondIsARestartWithANewTimeOrigin) {
  JointStateMap map({"a"});
  EXPECT_EQ(map.run_id(), 1u);
  EXPECT_EQ(map.Map({"a"}, {0.0}, {}, 100 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.Map({"a"}, {0.1}, {}, 900 * kMs), JointStateVerdict::kAccepted);
  EXPECT_NEAR(map.time_s(), 0.8, 1e-12);
  // 499 ms back: a late message of the same run, rejected.
  EXPECT_EQ(map.Map({"a"}, {0.2}, {}, 401 * kMs), JointStateVerdict::kStampNotIncreasing);
  EXPECT_EQ(map.run_id(), 1u);
  // 500 ms back or more: the robot's clock started again.
  EXPECT_EQ(map.Map({"a"}, {0.3}, {}, 1 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(map.run_id(), 2u);
  EXPECT_EQ(map.counters().restarts, 1u);
  EXPECT_EQ(map.time_s(), 0.0);
  EXPECT_EQ(map.dt_s(), 0.0);
  EXPECT_EQ(map.positions_rad(), (Values{0.3}));
  EXPECT_EQ(map.Map({"a"}, {0.3}, {}, 3 * kMs), JointStateVerdict::kAccepted);
  EXPECT_NEAR(map.time_s(), 0.002, 1e-12);
  EXPECT_EQ(map.counters().rejected(), 1u);
}

TEST(JointStateMap, BadJointListsAreConfigErrors) {
  EXPECT_THROW(JointStateMap(Names{}), core::ConfigError);
  try {
    JointStateMap map({"a", "a"});
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_STREQ(e.what(), "joint_names: joint a is named twice");
  }
  EXPECT_THROW(JointStateMap({"a", ""}), core::ConfigError);
}

}  // namespace
}  // namespace stiction::controller
