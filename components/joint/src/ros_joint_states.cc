#include "stiction/joint/ros_joint_states.h"

#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <stiction/wire/stiction.h>

#include <chrono>
#include <cmath>

#include "stiction/core/errors.h"
#include "stiction/dds/writer.h"

namespace stiction::joint {

namespace {

constexpr std::int64_t kNsPerS = 1000000000LL;
// JointNodeOptions::ros.rate_hz, the field a bad rate is reported as.
constexpr const char* kRateField = "ros.rate_hz";

std::int64_t SystemClockNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::uint64_t RosMirrorDecimation(double servo_period_s, double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz < 0.0) {
    throw core::ValidationError(kRateField, std::string(kRateField) + " = " +
                                                std::to_string(rate_hz) +
                                                " must be a finite rate >= 0 (0 turns the ROS 2 "
                                                "mirror off)");
  }
  if (rate_hz == 0.0) return 0;
  const double servo_rate_hz = 1.0 / servo_period_s;
  if (rate_hz > servo_rate_hz * (1.0 + 1e-9)) {
    throw core::ValidationError(
        kRateField, std::string(kRateField) + " = " + std::to_string(rate_hz) +
                        " must be <= the servo rate " + std::to_string(servo_rate_hz) +
                        " Hz (the mirror publishes every round(servo rate / rate) cycles)");
  }
  return static_cast<std::uint64_t>(std::max(1.0, std::round(servo_rate_hz / rate_hz)));
}

RosTime ToRosTime(std::int64_t time_ns) noexcept {
  std::int64_t sec = time_ns / kNsPerS;
  std::int64_t rest = time_ns % kNsPerS;
  if (rest < 0) {
    rest += kNsPerS;
    --sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rest)};
}

std::int64_t SimTimeNs(double sim_time_s) noexcept {
  return static_cast<std::int64_t>(std::llround(sim_time_s * 1e9));
}

struct RosJointStatesMirror::Impl {
  Impl(dds::Participant& participant, const std::string& topic_name,
       const std::string& writer_profile)
      : topic(topic_name), writer(participant, topic_name, {writer_profile, {}}) {}

  std::string topic;
  dds::Writer<sensor_msgs::msg::dds_::JointState_PubSubType> writer;
  sensor_msgs::msg::dds_::JointState_ message;
  std::uint64_t decimation{1};
  RosStampClock stamp_clock{RosStampClock::kSimulated};
  bool have_epoch{false};
  std::int64_t epoch_ns{0};  // kSystem: system time of simulated time 0
  std::uint64_t published{0};
};

RosJointStatesMirror::RosJointStatesMirror(dds::Participant& participant,
                                           const RosMirrorOptions& options, double servo_period_s,
                                           const std::vector<std::string>& lanes) {
  const std::uint64_t decimation = RosMirrorDecimation(servo_period_s, options.rate_hz);
  if (decimation == 0) {
    throw core::ValidationError(kRateField, std::string(kRateField) +
                                                " = 0: the ROS 2 mirror is off, nothing to "
                                                "construct");
  }
  if (!options.joint_names.empty() && options.joint_names.size() != lanes.size()) {
    throw core::ValidationError("ros.joint_names",
                                "ros.joint_names: " + std::to_string(options.joint_names.size()) +
                                    " name(s) for " + std::to_string(lanes.size()) +
                                    " lane(s); give one per lane, in lane order");
  }
  impl_ = std::make_unique<Impl>(participant, options.topic, options.writer_profile);
  impl_->decimation = decimation;
  impl_->stamp_clock = options.stamp_clock;
  // The strings and the three value sequences are set up here, so
  // OnStates() only overwrites numbers.
  sensor_msgs::msg::dds_::JointState_& m = impl_->message;
  m.header().frame_id(options.frame_id);
  m.name(options.joint_names.empty() ? lanes : options.joint_names);
  m.position(std::vector<double>(lanes.size(), 0.0));
  m.velocity(std::vector<double>(lanes.size(), 0.0));
  m.effort(std::vector<double>(lanes.size(), 0.0));
}

RosJointStatesMirror::~RosJointStatesMirror() {
  // Give reliable ROS readers the last samples (bounded; returns at once
  // without readers).
  impl_->writer.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500000000));
}

void RosJointStatesMirror::OnStates(const wire::JointState* states, std::size_t count) noexcept {
  Impl& s = *impl_;
  sensor_msgs::msg::dds_::JointState_& m = s.message;
  if (count == 0 || count != m.position().size()) return;
  const wire::JointState& state = states[0];
  if (state.sequence() % s.decimation != 0) return;
  std::int64_t stamp_ns = SimTimeNs(state.sim_time_s());
  if (s.stamp_clock == RosStampClock::kSystem) {
    if (!s.have_epoch) {
      s.epoch_ns = SystemClockNs() - stamp_ns;
      s.have_epoch = true;
    }
    stamp_ns += s.epoch_ns;
  }
  const RosTime t = ToRosTime(stamp_ns);
  m.header().stamp().sec(t.sec);
  m.header().stamp().nanosec(t.nanosec);
  for (std::size_t i = 0; i < count; ++i) {
    m.position()[i] = states[i].measured_position_rad();
    m.velocity()[i] = states[i].true_velocity_rad_s();
    m.effort()[i] = states[i].applied_torque_nm();
  }
  if (s.writer.Write(m)) ++s.published;
}

const std::string& RosJointStatesMirror::topic() const noexcept { return impl_->topic; }

std::int64_t RosJointStatesMirror::stamp_epoch_ns() const noexcept { return impl_->epoch_ns; }

std::uint64_t RosJointStatesMirror::published() const noexcept { return impl_->published; }

int RosJointStatesMirror::MatchedReaders() const noexcept { return impl_->writer.MatchedReaders(); }

}  // namespace stiction::joint
