// The ROS 2 controller's lanes as a group, without DDS: JointStateMap's
// accepted states in, one effort per lane out, all lanes' or none.
#include "stiction/controller/joint_group_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lane_test_support.h"
#include "stiction/core/trajectory.h"

namespace stiction::controller {
namespace {

using test::kLimit;
using test::Make;
using test::Pd;
constexpr std::int64_t kMs = 1'000'000;

JointGroupController Group(std::uint64_t cycles = 100000, double steady_from_s = 0.0,
                           EffortFeedback effort = EffortFeedback::kApplied) {
  std::vector<LaneController> lanes;
  lanes.push_back(Make(Pd(40.0), cycles));
  lanes.push_back(Make(Pd(20.0), cycles));
  return JointGroupController(std::move(lanes), steady_from_s, effort);
}

// The state lane controllers get from the group: numbered from 1, the map's
// time, its run as the source.
LaneStateSample Expected(std::uint64_t k, double time_s, double position_rad,
                         std::uint64_t run = 1) {
  LaneStateSample s;
  s.sequence = k;
  s.time_s = time_s;
  s.source_id = run;
  s.measured_position_rad = position_rad;
  return s;
}

TEST(JointGroupController, AnswersEveryLaneInLaneOrderWhateverTheMessageOrder) {
  JointStateMap map({"shoulder", "elbow"});
  JointGroupController group = Group();
  LaneController shoulder = Make(Pd(40.0));
  LaneController elbow = Make(Pd(20.0));
  const std::vector<double> shoulder_rad = {0.0, 1e-5, 3e-5, 4e-5};
  const std::vector<double> elbow_rad = {0.0, -2e-5, -1e-5, 2e-5};
  for (std::size_t k = 0; k < shoulder_rad.size(); ++k) {
    // The broadcaster's order, changing half way: the lanes do not see it.
    const std::vector<std::string> names =
        k < 2 ? std::vector<std::string>{"elbow", "shoulder"}
              : std::vector<std::string>{"shoulder", "wrist", "elbow"};
    const std::vector<double> positions =
        k < 2 ? std::vector<double>{elbow_rad[k], shoulder_rad[k]}
              : std::vector<double>{shoulder_rad[k], 9.0, elbow_rad[k]};
    const auto stamp = static_cast<std::int64_t>(100 + 2 * k) * kMs;  // 500 Hz
    ASSERT_EQ(map.Map(names, positions, {}, stamp), JointStateVerdict::kAccepted);
    ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
    const double t = 0.002 * static_cast<double>(k);
    const LaneAnswer a = shoulder.Update(Expected(k + 1, t, shoulder_rad[k]));
    const LaneAnswer b = elbow.Update(Expected(k + 1, t, elbow_rad[k]));
    ASSERT_EQ(group.efforts_nm().size(), 2u);
    EXPECT_EQ(group.efforts_nm()[0], a.torque_nm) << "state " << k;
    EXPECT_EQ(group.efforts_nm()[1], b.torque_nm) << "state " << k;
  }
  EXPECT_NE(group.efforts_nm()[0], group.efforts_nm()[1]) << "two lanes, two laws";
  EXPECT_LT(std::abs(group.efforts_nm()[0]), kLimit) << "not at the limit: a real comparison";
  EXPECT_EQ(group.published(), 4u);
  EXPECT_EQ(group.lanes()[0].counters().answered, 4u);
}

TEST(JointGroupController, TheScenarioDurationOnTheRobotsClockEndsTheRun) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group(10);  // 10 cycles of 1 ms: 10 ms
  ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, 0), JointStateVerdict::kAccepted);
  EXPECT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, 9 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, 10 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(group.Answer(map, false), JointGroupAction::kFinished);
  EXPECT_EQ(group.published(), 2u);
}

TEST(JointGroupController, ARestartedRobotClockStartsEveryLaneANewRun) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group();
  for (std::int64_t k = 0; k < 5; ++k) {
    ASSERT_EQ(map.Map({"a", "b"}, {0.01, 0.02}, {}, (1000 + k) * kMs),
              JointStateVerdict::kAccepted);
    ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  }
  // The clock goes back a second: t = 0 again, run 2.
  ASSERT_EQ(map.Map({"a", "b"}, {0.01, 0.02}, {}, 4 * kMs), JointStateVerdict::kAccepted);
  ASSERT_EQ(map.run_id(), 2u);
  ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  EXPECT_EQ(group.lanes()[0].counters().restarts, 1u);
  EXPECT_EQ(group.lanes()[1].counters().restarts, 1u);
  // A fresh lane on its first state commands the same.
  LaneController fresh = Make(Pd(40.0));
  EXPECT_EQ(group.efforts_nm()[0], fresh.Update(Expected(6, 0.0, 0.01, 2)).torque_nm);
}

TEST(JointGroupController, TheFirstStateAfterASilenceIsAHeldCommandForEveryLane) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group();
  ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, 0), JointStateVerdict::kAccepted);
  group.Answer(map, false);
  ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, 200 * kMs), JointStateVerdict::kAccepted);
  EXPECT_EQ(group.Answer(map, true), JointGroupAction::kPublish);
  EXPECT_EQ(group.lanes()[0].counters().held, 1u);
  EXPECT_EQ(group.lanes()[1].counters().held, 1u);
}

TEST(JointGroupController, PeakErrorsCountFromTheSteadyStateStart) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group(100000, 0.5);
  const core::Trajectory trajectory(test::PaperSine());
  // 0.01 rad behind on a before 0.5 s, 0.001 rad behind after; b on θd.
  for (std::int64_t ms = 0; ms <= 1000; ms += 100) {
    const double t = static_cast<double>(ms) * 1e-3;
    const double desired = trajectory.At(t).position_rad;
    const double a = desired - (t < 0.5 ? 0.01 : 0.001);
    ASSERT_EQ(map.Map({"a", "b"}, {a, desired}, {}, ms * kMs), JointStateVerdict::kAccepted);
    ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  }
  EXPECT_NEAR(group.peak_error_rad()[0], 0.001, 1e-12);
  EXPECT_NEAR(group.peak_error_rad()[1], 0.0, 1e-12);
}

// JointState.effort says what the robot did with the last published effort:
// 0 where it was not is a joint applying nothing (safe, not armed), another
// value is an older effort held; either way the lane does not adapt on it.
// Without efforts every published effort counts as applied.
TEST(JointGroupController, TheReportedEffortSaysWhetherTheLastEffortWasApplied) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group();
  const core::Trajectory trajectory(test::PaperSine());
  std::int64_t ms = 0;
  const auto answer = [&](const std::vector<double>& effort) {
    const double t = static_cast<double>(ms) * 1e-3;
    const double behind = trajectory.At(t).position_rad - 1e-3;  // a torque to send
    EXPECT_EQ(map.Map({"a", "b"}, {behind, behind}, {}, effort, ms * kMs),
              JointStateVerdict::kAccepted);
    ms += 1;
    EXPECT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
    return group.efforts_nm();
  };
  std::vector<double> sent = answer({0.0, 0.0});  // the first state: nothing sent yet
  ASSERT_GT(std::abs(sent[0]), 10 * JointGroupController::kEffortToleranceNm);
  sent = answer(sent);  // applied as sent
  EXPECT_EQ(group.lanes()[0].counters().not_applied, 0u);
  EXPECT_EQ(group.lanes()[0].counters().held, 0u);
  sent = answer({0.0, sent[1]});  // a: nothing applied; b: as sent
  EXPECT_EQ(group.lanes()[0].counters().not_applied, 1u);
  EXPECT_EQ(group.lanes()[0].counters().reentries, 1u) << "a safe state: the reference re-seeds";
  EXPECT_EQ(group.lanes()[1].counters().not_applied, 0u);
  sent = answer({sent[0], 0.5 * sent[1]});  // b: another effort than the one sent
  EXPECT_EQ(group.lanes()[1].counters().held, 1u);
  EXPECT_EQ(group.lanes()[0].counters().not_applied, 1u);
  sent = answer({});  // no efforts reported: applied
  EXPECT_EQ(group.lanes()[1].counters().held, 1u);
  EXPECT_EQ(group.lanes()[1].counters().not_applied, 0u);
}

// A robot whose effort is a measurement (the default): a reported effort far
// from the one sent says nothing about what was applied, and the lanes learn.
TEST(JointGroupController, AMeasuredEffortIsNotReadAsWhatWasApplied) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group(100000, 0.0, EffortFeedback::kMeasured);
  const core::Trajectory trajectory(test::PaperSine());
  for (std::int64_t ms = 0; ms < 5; ++ms) {
    const double behind = trajectory.At(static_cast<double>(ms) * 1e-3).position_rad - 1e-3;
    ASSERT_EQ(map.Map({"a", "b"}, {behind, behind}, {}, {0.0, 0.5}, ms * kMs),
              JointStateVerdict::kAccepted);
    ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(group.lanes()[i].counters().not_applied, 0u) << "lane " << i;
    EXPECT_EQ(group.lanes()[i].counters().held, 0u) << "lane " << i;
  }
}

// States lost, or a stall: the interval is several of the stream's periods,
// over which the robot held an older effort. The lanes difference over it
// (the real dt) but do not adapt on it.
TEST(JointGroupController, AnIntervalOfSeveralPeriodsIsAHeldCommand) {
  JointStateMap map({"a", "b"});
  JointGroupController group = Group();
  for (const std::int64_t ms : {0, 2, 4, 6, 10, 12, 42, 44}) {
    ASSERT_EQ(map.Map({"a", "b"}, {0.0, 0.0}, {}, ms * kMs), JointStateVerdict::kAccepted);
    ASSERT_EQ(group.Answer(map, false), JointGroupAction::kPublish);
  }
  // 4 ms (2 periods) is not a gap of 2.5; 30 ms is.
  EXPECT_EQ(group.lanes()[0].counters().held, 1u);
  EXPECT_EQ(group.lanes()[1].counters().held, 1u);
}

}  // namespace
}  // namespace stiction::controller
