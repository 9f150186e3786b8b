#pragma once

// The joint's command gate: which torque commands from the wire are applied,
// which are rejected (counted, never applied), and when the joint is in its
// safe state. Plain values only — no DDS, no clock, no logging — so the
// lockstep and real-time drivers, the unit tests and the fuzzer all run the
// same rules.

#include <array>
#include <cstdint>

#include "stiction/core/compensator.h"

namespace stiction::joint {

/// Why a command is refused (anything but kAccept is counted and never
/// applied). The order is the order of the checks.
enum class CommandVerdict {
  kAccept,
  kOtherLane,    // lane_id is not the joint's
  kNotFinite,    // NaN or ±inf torque (or planned torque), or more planned periods than exist
  kBeyondLimit,  // |torque| (or a planned torque's) > 2 × torque limit
  kStale,        // answers a state at or before the last applied command's (not a repeat)
  /// The last applied command again (same state, same torque): the
  /// controller's repeat after a resent state (lockstep), or a redelivery.
  /// Dropped and counted as a duplicate, not a rejection (no fault flag).
  kDuplicate,
  kFuture,  // answers a state the joint has not published yet
};
const char* CommandVerdictName(CommandVerdict verdict);

/// A torque command as the gate sees it (the fields of wire::TorqueCommand).
struct GateCommand {
  std::uint32_t lane_id{0};
  std::uint64_t answers_sequence{0};  // the JointState.sequence it answers
  double torque_nm{0.0};              // [N·m]
  /// The planned-torque horizon (core::ControlOutput::planned_torque_nm): the
  /// first `planned_periods` entries are what the controller would command
  /// 1, 2, … periods later. 0: no plan (a ROS 2 effort array, a compensator
  /// that does not plan), the joint holds torque_nm.
  std::uint32_t planned_periods{0};
  std::array<double, core::kCommandHorizon> planned_torque_nm{};
};

/// The torque the joint applies `periods_ahead` = n periods after the state
/// the command `last` answers, when no newer command has come: n >= 1 is the
/// n-th consecutive missing period, or a late answer applied n periods on.
/// planned_torque_nm[n − 1], past its planned periods the last planned value,
/// and torque_nm for n = 0 or without a plan (the zero-order hold of a drive).
double MissingCommandTorque(const GateCommand& last, std::uint64_t periods_ahead);

struct CommandGateParams {
  std::uint32_t lane_id{0};
  double torque_limit_nm{0.0};  // [N·m] the joint's limit; commands up to 2× it are accepted
  /// Real time: no valid command for longer than this is a lost controller [ns].
  std::int64_t command_timeout_ns{20'000'000};
  /// Real time: consecutive on-time commands that re-arm the joint.
  int rearm_after_commands{10};
};

struct GateCounters {
  std::uint64_t applied{0};
  std::uint64_t rejected{0};
  std::uint64_t duplicates{0};  // CommandVerdict::kDuplicate: dropped, not rejected
  std::uint64_t late{0};        // answered an older state (lockstep: dropped; real time: applied)
  std::uint64_t missing{0};     // real time: no valid command in a cycle's answer window
  std::uint64_t safe_state_entries{0};
};

/// What the end of a real-time answer window changed.
enum class SafetyTransition { kNone, kEnteredSafeState, kArmed };

class CommandGate {
 public:
  explicit CommandGate(const CommandGateParams& params) : params_(params) {}

  static constexpr double kRejectAboveLimitFactor = 2.0;

  /// The verdict on `cmd` while the joint's latest published state is
  /// `current_sequence`. Changes nothing.
  CommandVerdict Check(const GateCommand& cmd, std::uint64_t current_sequence) const;

  /// Check(), and a rejected command is counted, flagged for this cycle and
  /// breaks the run of on-time commands. Nothing is applied either way.
  CommandVerdict Screen(const GateCommand& cmd, std::uint64_t current_sequence);

  /// A command refused before Check() could see it (its wire form was bad:
  /// a ROS 2 effort array of the wrong size, non-finite, or too old): counted
  /// and flagged as a rejection, and it breaks the run of on-time commands,
  /// as a rejection by Screen() does.
  void Reject();

  /// Applies an accepted command: its torque is held from now on (and its
  /// plan kept for missing periods, see CloseWindow); counts it.
  void Apply(const GateCommand& cmd);

  /// Lockstep: an accepted command that answers an older state than the
  /// current one is counted late and not applied.
  void CountLateUnapplied() { ++counters_.late; }

  /// Real time: the joint starts disarmed at `now_ns`; the first commands arm
  /// it by the re-arm rule.
  void StartDisarmed(std::int64_t now_ns);

  /// Real time: the end of cycle k's answer window. `newest` is the newest
  /// accepted command taken in the window (nullptr: none). Applies it (late
  /// when it does not answer k: an answer to state j plays its plan k − j
  /// periods on, MissingCommandTorque, which without a plan is its torque),
  /// or counts the cycle missing and plays the last applied command's plan
  /// one period further; then the safe
  /// state is entered when the controller is lost (liveliness lost, or no
  /// valid command for longer than the timeout) and left after
  /// rearm_after_commands consecutive on-time commands.
  SafetyTransition CloseWindow(const GateCommand* newest, std::uint64_t k, std::int64_t now_ns,
                               bool liveliness_lost);

  /// The torque to apply over the next period [N·m]: zero in the safe state,
  /// otherwise the last applied command's torque, or while commands are
  /// missing its planned torque for the period (the plant clamps it to the
  /// limit).
  double TorqueToApply() const { return safe_ ? 0.0 : held_torque_nm_; }

  /// Clears the per-cycle flags, once the state describing the cycle they
  /// belong to has been filled (they must reach the wire before they reset).
  void NextCycle() { rejected_this_cycle_ = late_this_cycle_ = missing_this_cycle_ = false; }

  const GateCounters& counters() const { return counters_; }
  double held_torque_nm() const { return held_torque_nm_; }
  /// Periods since the state the last applied command answers, less one
  /// (0 on time; its plan entry in use is this one, MissingCommandTorque).
  std::uint64_t plan_period() const { return plan_period_; }
  bool safe() const { return safe_; }
  bool controller_lost() const { return controller_lost_; }
  bool rejected_this_cycle() const { return rejected_this_cycle_; }
  bool late_this_cycle() const { return late_this_cycle_; }
  bool missing_this_cycle() const { return missing_this_cycle_; }
  int fresh_streak() const { return fresh_streak_; }
  std::int64_t last_valid_ns() const { return last_valid_ns_; }

 private:
  CommandGateParams params_;
  GateCounters counters_;
  std::uint64_t last_answered_{0};
  bool have_applied_{false};
  GateCommand last_applied_;
  std::uint64_t plan_period_{0};
  double held_torque_nm_{0.0};  // what TorqueToApply() applies outside the safe state
  bool safe_{false};
  bool controller_lost_{false};
  bool rejected_this_cycle_{false};
  bool late_this_cycle_{false};
  bool missing_this_cycle_{false};
  int fresh_streak_{0};
  std::int64_t last_valid_ns_{0};
};

}  // namespace stiction::joint
