#pragma once

// One lane's controller without DDS (the split of ros2_control's
// controllers): a compensator, the trajectory it tracks, and the rules for
// answering the joint's states — repeats, restarts of the joint, the torque
// limit, and the bumpless re-entry after the joint's safe state. The DDS node
// maps wire samples to LaneStateSample and publishes what Update() returns;
// the unit tests drive it with plain values.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "stiction/core/compensator.h"
#include "stiction/core/trajectory.h"

namespace stiction::controller {

/// What the controller reads of one joint state (wire::JointState, mapped by
/// the node).
struct LaneStateSample {
  std::uint64_t sequence{0};          // servo cycle k
  double measured_position_rad{0.0};  // θm(k) [rad]
  bool safe_state{false};             // the joint applies zero torque (safe or not armed)
  bool torque_saturated{false};       // the joint clipped the previous command
  bool command_rejected{false};       // the joint's gate rejected the previous command
  /// Real time: no answer to the previous state arrived in its window (the
  /// joint played the plan of the command before, or held it without one),
  /// or an older answer was applied.
  bool command_missing{false};
  bool command_late{false};
  /// Which joint run sent the state (a hash of its DDS writer's GUID): a new
  /// source is a restarted joint. 0: unknown.
  std::uint64_t source_id{0};
  /// A stamped state stream (ROS 2 JointState: no servo cycle to count): the
  /// state's time since the first state [s]. When finite, θd = θd(time_s),
  /// the compensator's dt is time_s minus the previous state's (the real
  /// interval, at any rate, regular or not), and the run ends at
  /// time_s >= cycles·Ts; the sequence still orders the states. NaN: the
  /// servo clock, t = sequence·Ts.
  double time_s{std::numeric_limits<double>::quiet_NaN()};
};

/// Re-entry after the joint's safe state (bumpless transfer). While the joint
/// applies nothing, the reference the compensator sees is re-seeded onto the
/// joint, θr = θm and θ̇r = θ̇m (so e = 0, ė = 0: no stale error rate and
/// nothing for the adaptive law to integrate). Once the joint applies
/// commands again, the offset x = θr − θd returns to 0 critically damped,
/// ẍ = −2ẋ/τ − x/τ², never faster than max_rate_rad_s, so the PD-type term
/// brings the joint back to θd along a smooth path instead of with a torque
/// step kv·(ė + Λe).
///
/// Delay-degraded mode. In real time a command that misses its answer window
/// is applied one or more periods late (or the joint holds the one before),
/// so the loop's delay grows by a period. The shipped gains have no margin
/// for that: kv·Ts/M = 40·0.001/0.02 = 2 on the nominal joint, and one extra
/// period of delay held for 100 cycles drives pd, model and srwnn-tuned alike
/// into an oscillation at the torque limit (LaneController.
/// ASustainedLatePeriodIsStableInTheDegradedMode measures it; kv = 10,
/// kv·Ts/M = 0.5, holds a sustained delay of 1 and 2 periods, kv = 20 does
/// not). A delay that lasts is what does harm: 20 cycles one period late
/// leave pd as it was and cost the model lane 6.8× its peak, 100 cycles put
/// every lane at the limit; a single late command does nothing measurable. So
/// once at least `delay_trigger_states` of the last 8 states say an older
/// answer was applied (command_late), and for `delay_hold_s` after the last
/// such state, the PD-type gain is kv·delay_gain_scale; then it returns to kv
/// along a ramp of `delay_ramp_s`. An isolated late command, common on a busy
/// host, leaves kv alone: the lanes that lean on kv, pd and srwnn-tuned, track
/// more loosely with kv/4. So do missing commands (the joint plays the
/// last command's planned torques, or holds it): lost packets are random and
/// short, a burst of 19 stays bounded
/// (LaneController.BurstsOfLateOrMissingCommandsAtAReversalStayBounded), and
/// with kv/4 after every 3 of 8 missing the pd-robust lane lost half its
/// tracking under 10 % DATA loss (Faults.TenPercentLoss: 1.52e-2 rad against
/// 5.31e-3 in process).
/// Feedforward, network and robust terms are unchanged; in lockstep no state
/// is ever late, so the gain is exactly kv there.
struct RecoveryParams {
  double time_constant_s{0.15};   // τ [s]
  double max_rate_rad_s{0.2};     // bound on |d(θr − θd)/dt| [rad/s]
  double delay_gain_scale{0.25};  // kv factor in the delay-degraded mode, in (0, 1]
  double delay_hold_s{0.02};      // degraded for this long after the last late state [s]
  double delay_ramp_s{0.05};      // then back to kv over this long [s]
  int delay_trigger_states{3};    // late states among the last 8 that start it, 1..8
  /// Throws core::ValidationError naming `prefix.<field>`.
  void Validate(const std::string& prefix = "recovery") const;
};

/// What Update() asks the node to do with a state.
enum class LaneAction {
  kIgnore,    // another run's or an out-of-order state: nothing to send
  kAnswer,    // a new command (and diagnostics) answering the state
  kRepeat,    // the joint resent a state already answered: resend the answer
  kFinished,  // the joint's final state (sequence == cycles): the run is over
};

struct LaneAnswer {
  LaneAction action{LaneAction::kIgnore};
  std::uint64_t answers_sequence{0};
  double torque_nm{0.0};       // τ sent, within ±torque_limit_nm [N·m]
  core::ControlOutput output;  // the compensator's output (τ before the limit)
  core::Setpoint desired;      // θd(k·Ts) of the trajectory
  core::Setpoint reference;    // what the compensator tracked (θd, or the re-entry path)
  bool clamped{false};         // |output.torque_nm| was beyond the limit
  /// The compensator's planned torques within ±torque_limit_nm (what the
  /// joint plays while commands are missing; TorqueCommand.planned_torque_nm):
  /// the first `planned_periods` are set, 0 = the joint holds torque_nm.
  int planned_periods{0};
  std::array<double, core::kCommandHorizon> planned_torque_nm{};
};

struct LaneControllerCounters {
  std::uint64_t answered{0};
  std::uint64_t skipped{0};      // states superseded before they were seen (gaps)
  std::uint64_t ignored{0};      // out of order, or from a replaced joint run
  std::uint64_t repeated{0};     // resent answers
  std::uint64_t restarts{0};     // a new joint run was detected (compensator reset)
  std::uint64_t clamped{0};      // answers limited to the torque limit
  std::uint64_t not_applied{0};  // states saying the previous output was not applied
  std::uint64_t held{0};         // ... or that the joint held an older command (missing, late)
  std::uint64_t reentries{0};    // safe state → applying again
  std::uint64_t degraded{0};     // answers computed with kv lowered (delay-degraded mode)
};

class LaneController {
 public:
  /// `torque_limit_nm` is the joint's: commands are limited to it, and a
  /// limited command counts as saturated for the adaptive law. Throws
  /// core::ValidationError on bad parameters.
  LaneController(std::unique_ptr<core::Compensator> compensator,
                 const core::TrajectoryParams& trajectory, double servo_period_s,
                 std::uint64_t cycles, double torque_limit_nm, const RecoveryParams& recovery);

  /// Decides what to do with state `s`, and for a new state runs the
  /// compensator once. Never throws, never allocates.
  LaneAnswer Update(const LaneStateSample& s);

  /// The answer last sent (what a kRepeat resends).
  const LaneAnswer& last_answer() const { return last_; }
  const LaneControllerCounters& counters() const { return counters_; }
  const core::Compensator& compensator() const { return *compensator_; }
  /// True while the reference follows the re-entry path (θr ≠ θd).
  bool recovering() const { return recovering_; }
  /// x = θr − θd [rad].
  double reference_offset_rad() const { return offset_rad_; }
  /// The factor on kv of the last answer (1 outside the delay-degraded mode).
  double feedback_gain_scale() const { return gain_scale_; }

 private:
  core::Setpoint Reference(const core::Setpoint& desired, const LaneStateSample& s, double dt_s);
  void StartRun(std::uint64_t source_id);
  double GainScale(bool late, double dt_s);

  std::unique_ptr<core::Compensator> compensator_;
  core::Trajectory trajectory_;
  double servo_period_s_;
  std::uint64_t cycles_;
  double torque_limit_nm_;
  RecoveryParams recovery_;

  bool have_previous_{false};
  std::uint64_t previous_{0};
  double previous_time_s_{0.0};  // stamped streams: time_s of the previous state
  std::uint64_t source_id_{0};
  std::array<std::uint64_t, 4> retired_sources_{};  // runs replaced by a restart
  std::size_t next_retired_{0};
  bool clamped_last_{false};
  bool recovering_{false};
  bool was_safe_{false};
  double offset_rad_{0.0};
  double offset_rate_rad_s_{0.0};
  double since_delay_s_{std::numeric_limits<double>::infinity()};  // since degraded
  std::uint8_t late_history_{0};  // bit i: the state i answers ago said command_late
  double gain_scale_{1.0};
  core::ReferenceHorizon horizon_;  // θd over the next periods (the compensator's plan)
  LaneAnswer last_;
  LaneControllerCounters counters_;
};

}  // namespace stiction::controller
