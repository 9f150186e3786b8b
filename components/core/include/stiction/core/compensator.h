#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "stiction/core/trajectory.h"

namespace stiction::core {

/// What the joint did with the compensator's previous output: the fault flags
/// of the state that follows it (in process: the plant's own flags).
///
/// An adaptive law must know this. The paper's Lyapunov argument for
/// dŴ/dt = λ·v_p·r assumes that the commanded torque is the applied one, so
/// that r is driven by the network's estimation error f − f̂. When the output
/// is not applied (the joint is in its safe state or not yet armed, or the
/// command was rejected) or is clipped at the torque limit, r grows for
/// reasons f̂ cannot change, and integrating it winds the weights up (see
/// README "Recovery").
struct Actuation {
  bool applied{true};     // false: safe state, not armed, or the command was rejected
  bool saturated{false};  // the command was clipped at the torque limit
  /// Whether the adaptive law may integrate this cycle's data.
  bool adaptation_valid() const { return applied && !saturated; }
};

/// Periods of the planned-torque horizon: how many servo periods ahead a
/// compensator says what it would command (ControlOutput::planned_torque_nm),
/// for the joint to play while no command reaches it (README "Recovery";
/// the wire's TorqueCommand carries the same number). The longest bursts of
/// missing commands measured over DDS on a busy host were 19 periods; the
/// joint's default command timeout (20 ms, 20 periods at 1 ms) sends it to
/// its safe state after that anyway. 24 covers both with a margin and costs
/// 192 bytes a command.
inline constexpr int kCommandHorizon = 24;

/// The reference over the coming periods: setpoints[h] is θd at
/// (k + 1 + h)·Ts, the reference of the state the joint would publish h + 1
/// periods after the one being answered.
struct ReferenceHorizon {
  double period_s{0.0};  // Ts, the spacing of the setpoints [s]
  std::array<Setpoint, kCommandHorizon> setpoints{};
};

/// What a compensator sees each servo cycle: the setpoint, the measured
/// position (position-only feedback; velocity is never measured) and what the
/// joint did with the previous output.
struct ControlInput {
  Setpoint desired;
  double measured_position_rad{0.0};
  Actuation previous;
  /// The reference (`desired`) was moved onto the joint this cycle, a jump
  /// (the lane controller's safe-state entry, README "Recovery"): ė is not
  /// differenced across it (the error filter restarts, ė = 0 this cycle).
  bool reference_reseeded{false};
  /// Factor on the PD-type gain kv for this cycle (the lane controller's
  /// delay-degraded mode, README "Recovery"): 1 normally; below 1 while
  /// the joint reports that commands land late or not at all, which adds a
  /// period of loop delay the shipped gains have no margin for.
  double feedback_gain_scale{1.0};
  /// The reference over the next kCommandHorizon periods, if the caller knows
  /// it (the lane controller on the servo clock, outside the re-entry path);
  /// nullptr: not known, the compensator plans nothing (the joint holds τ).
  const ReferenceHorizon* planned_reference{nullptr};
};

/// What it computes.
struct ControlOutput {
  double torque_nm{0.0};             // τ
  double friction_estimate_nm{0.0};  // f̂ (SRWNN output or fitted-model friction)
  double tracking_error_rad{0.0};    // e = θd − θ
  double filtered_error_rad_s{0.0};  // r = ė + Λe
  double weight_norm{std::numeric_limits<double>::quiet_NaN()};  // ‖Ŵ‖₂; NaN if none
  bool input_rejected{false};  // this cycle's input was not finite: τ held
  /// The planned-torque horizon: planned_torque_nm[h] is what the compensator
  /// would command in answer to the state h + 1 periods later, if the joint
  /// followed the planned reference (ControlInput::planned_reference) and no
  /// new measurement came in. The joint plays it while commands are missing
  /// (joint::CommandGate). Only the first `planned_periods` entries are set;
  /// 0 (the default of every compensator that does not plan) means the joint
  /// holds τ, a zero-order hold.
  int planned_periods{0};
  std::array<double, kCommandHorizon> planned_torque_nm{};
};

/// Filtered-error feedback shared by all compensators: e = θd − θm,
/// ė from the backward difference of e (optionally low-passed with a
/// first-order filter of cut-off `error_rate_filter_hz`; 0 = plain difference),
/// r = ė + Λe, and the PD-type term kv·r.
struct FeedbackParams {
  double lambda_per_s{5.0};          // Λ [1/s]
  double kv_nm_s_rad{40.0};          // kv [N·m·s/rad]
  double error_rate_filter_hz{0.0};  // first-order low-pass on ė [Hz]; 0 = off
  void Validate(const std::string& prefix = "feedback") const;
};

/// State of the filtered-error estimator (explicit, resettable).
class FilteredError {
 public:
  explicit FilteredError(const FeedbackParams& params) : params_(params) {}
  /// Updates e, ė, r from one sample. The first sample after Reset() gives ė = 0.
  void Update(double desired_position_rad, double measured_position_rad, double servo_period_s);
  /// The same from a compensator's input, restarting first if its reference
  /// was reseeded (ControlInput::reference_reseeded).
  void Update(const ControlInput& input, double servo_period_s);
  double error_rad() const { return error_rad_; }
  double error_rate_rad_s() const { return error_rate_rad_s_; }
  double filtered_error_rad_s() const { return filtered_error_rad_s_; }
  /// The PD-type term kv·r, with kv scaled by `input.feedback_gain_scale`.
  double FeedbackTorque(const ControlInput& input) const {
    return input.feedback_gain_scale * params_.kv_nm_s_rad * filtered_error_rad_s_;
  }
  void Reset();

 private:
  FeedbackParams params_;
  bool has_previous_{false};
  double error_rad_{0.0};
  double error_rate_rad_s_{0.0};
  double filtered_error_rad_s_{0.0};
};

/// A friction compensator. Update() never throws and never allocates: a
/// non-finite input is rejected (counted, the previous torque held, no state
/// changes) so the loop keeps running.
class Compensator {
 public:
  virtual ~Compensator() = default;
  virtual ControlOutput Update(const ControlInput& input, double servo_period_s) = 0;
  virtual void Reset() = 0;
  /// The registered name of its kind ("pd", "srwnn", ...; compensator_registry.h).
  virtual const char* type() const = 0;
  /// Whether it fills ControlOutput::planned_torque_nm from
  /// ControlInput::planned_reference; the caller builds the reference only
  /// then (kCommandHorizon trajectory evaluations a cycle saved for the rest).
  virtual bool plans_torque() const { return false; }
  std::uint64_t rejected_inputs() const { return rejected_inputs_; }

 protected:
  /// Common rejection: true (and the held output is returned via `held`) if
  /// any input is non-finite.
  bool RejectIfNotFinite(const ControlInput& input, ControlOutput& held);
  ControlOutput last_output_;
  std::uint64_t rejected_inputs_{0};
};

/// PD-type baseline τ = kv·r, r = ė + Λe.
class PdCompensator final : public Compensator {
 public:
  static constexpr const char* kType = "pd";
  using Params = FeedbackParams;
  /// Validates `params` as the `feedback:` section under `prefix`.
  static void ValidateParams(const Params& params, const std::string& prefix);

  explicit PdCompensator(const FeedbackParams& params);
  ControlOutput Update(const ControlInput& input, double servo_period_s) override;
  void Reset() override;
  const char* type() const override { return kType; }

 private:
  FeedbackParams params_;
  FilteredError error_;
};

/// Open-loop torque for presliding identification (θd is ignored): from rest,
/// a slow triangle 0 → +A → −A → 0 at ramp_rate (the hysteretic presliding
/// curve, whose quasi-static stiffness is σ0), then torque steps
/// 0 → +S → 0 → −S → 0 held step_hold_s each (the bristle mode √(σ0/M),
/// damped by σ1), with rest_s at zero torque before, between and after.
/// A and S must stay below the break-away torque (about Fs).
struct TorqueProfileParams {
  double peak_torque_nm{0.6};  // A [N·m]
  double ramp_rate_nm_s{0.5};  // [N·m/s]
  double step_torque_nm{0.3};  // S [N·m]
  double step_hold_s{0.3};
  double rest_s{0.2};
  void Validate(const std::string& prefix = "torque_profile") const;
  /// 3·rest + 4·A/rate + 4·hold [s].
  double Duration() const;
  /// The torque at time t from the start [N·m].
  double TorqueAt(double time_s) const;
};

/// Plays a TorqueProfileParams profile, one servo period per Update (its own
/// cycle count is the time): τ(k) = profile(k·Ts). Reports e = θd − θm.
class TorqueProfileCompensator final : public Compensator {
 public:
  static constexpr const char* kType = "torque-profile";
  using Params = TorqueProfileParams;
  /// Validates `params` as the `torque_profile:` section under `prefix`.
  static void ValidateParams(const Params& params, const std::string& prefix);

  explicit TorqueProfileCompensator(const TorqueProfileParams& params);
  ControlOutput Update(const ControlInput& input, double servo_period_s) override;
  void Reset() override;
  const char* type() const override { return kType; }

 private:
  TorqueProfileParams params_;
  std::uint64_t cycle_{0};
};

}  // namespace stiction::core
