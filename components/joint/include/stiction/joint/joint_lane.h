#pragma once

// One simulated joint of a joint process, without DDS (the split of
// ros2_control's hardware interfaces): the plant, its command gate and
// counters, and the state message it publishes. The node maps wire commands
// to GateCommand and publishes what FillState() writes; a driver (lockstep or
// real time) decides when each lane screens, applies and steps. The unit
// tests drive it with plain values.

#include <cstdint>
#include <string>

#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"
#include "stiction/joint/command_gate.h"

namespace stiction::wire {
class JointState;
}

namespace stiction::joint {

/// Safety of the real-time loop: when no valid command has arrived for
/// `command_timeout_s` (or the controller's writer lost liveliness), the joint
/// applies zero torque, flags kFaultSafeState and logs it; it re-arms after
/// `rearm_after_commands` consecutive valid commands that answer the latest
/// state. The joint starts disarmed: the first commands arm it by the same rule.
struct SafetyParams {
  double command_timeout_s{0.02};
  int rearm_after_commands{10};
  void Validate() const;
};

/// What a lane counted over its run (its gate's counters and its cycles).
struct JointLaneCounters {
  std::uint64_t cycles{0};
  std::uint64_t applied_commands{0};
  std::uint64_t late_commands{0};
  std::uint64_t missing_commands{0};
  std::uint64_t rejected_commands{0};
  std::uint64_t duplicate_commands{0};  // repeats of the applied answer (dropped, not rejected)
  std::uint64_t safe_state_entries{0};
};

class JointLane {
 public:
  /// `joint`: this lane's joint (a robot's joints differ); load, drift, seed
  /// and the servo period are the scenario's. `lane_id` is its wire id
  /// (dds::LaneId of the name).
  JointLane(const core::ScenarioParams& scenario, const core::JointParams& joint, std::string lane,
            std::uint32_t lane_id, const SafetyParams& safety);

  /// Screens a command through the gate against the current state (a
  /// rejected one is counted and flagged, never applied).
  CommandVerdict Screen(const GateCommand& cmd) { return gate_.Screen(cmd, sequence_); }

  /// A command the gate never saw, refused for its wire form (see
  /// CommandGate::Reject()).
  void Reject() { gate_.Reject(); }

  /// Lockstep: screens `cmd`; an accepted answer to the current state is
  /// held for the next Step() (true), an accepted older one is counted late
  /// and dropped (false), anything else is not applied (false).
  bool OfferLockstep(const GateCommand& cmd, CommandVerdict* verdict = nullptr);

  /// Real time: the joint is disarmed from `now_ns` until the re-arm rule is met.
  void StartDisarmed(std::int64_t now_ns) { gate_.StartDisarmed(now_ns); }
  /// Real time, inside the answer window of the current state: screens `cmd`
  /// and keeps the newest accepted one. True once it answers the current
  /// state (the lane needs nothing more this window).
  bool OfferRealtime(const GateCommand& cmd, CommandVerdict* verdict = nullptr);
  /// Real time: the end of the current state's answer window (see
  /// CommandGate::CloseWindow); forgets the window's command.
  SafetyTransition CloseWindow(std::int64_t now_ns, bool liveliness_lost);
  bool answered_on_time() const { return on_time_; }

  /// Fills the state message of the current cycle (draws the encoder noise)
  /// and starts the gate's next cycle of flags. `stamp_ns`: the send time.
  void FillState(wire::JointState& s, std::int64_t stamp_ns);
  /// Applies the gate's torque over one servo period; the next cycle begins.
  void Step();

  const std::string& lane() const { return lane_; }
  std::uint32_t lane_id() const { return lane_id_; }
  std::uint64_t sequence() const { return sequence_; }
  std::uint64_t cycles() const { return cycles_; }
  bool finished() const { return sequence_ >= cycles_; }
  const CommandGate& gate() const { return gate_; }
  const core::JointPlant& plant() const { return plant_; }
  JointLaneCounters counters() const;

 private:
  std::string lane_;
  std::uint32_t lane_id_;
  double servo_period_s_;
  std::uint64_t cycles_;
  core::JointPlant plant_;
  CommandGate gate_;
  std::uint64_t sequence_{0};
  std::uint64_t stepped_{0};
  GateCommand newest_;  // real time: the newest accepted command of the window
  bool have_newest_{false};
  bool on_time_{false};
};

}  // namespace stiction::joint
