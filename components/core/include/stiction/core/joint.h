#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stiction/core/friction.h"
#include "stiction/core/unmodelled_friction.h"

namespace stiction::core {

/// Incremental encoder: the measured position is quantised to
/// 2π/counts_per_rev after seeded Gaussian noise is added.
struct EncoderParams {
  std::int64_t counts_per_rev{0};  // 0: ideal (no quantisation)
  double noise_std_rad{0.0};       // σ of additive Gaussian noise [rad]
  void Validate(const std::string& prefix = "encoder") const;
};

/// A change of the external load at a given time (the new values replace the
/// old ones from `at_s` on).
struct LoadStep {
  double at_s{0.0};
  double constant_nm{0.0};
  double brake_nm{0.0};
};

/// External load torque opposing the joint: a constant torque (gravity-like
/// offset) plus a velocity-opposing brake such as the paper's magnetic powder
/// brake, τ_brake = brake_nm·tanh(v / brake_smoothing_rad_s) (a powder brake's
/// torque is set by its coil current and opposes motion; the tanh keeps it
/// continuous through v = 0).
struct LoadParams {
  double constant_nm{0.0};
  double brake_nm{0.0};
  double brake_smoothing_rad_s{1e-3};
  std::vector<LoadStep> steps;
  void Validate(const std::string& prefix = "load") const;
};

/// Friction drift: from start_s the friction parameters move linearly, over
/// ramp_s (0: a step), to nominal × scale. Events apply in time order; a later
/// event's scales replace an earlier one's.
struct DriftEvent {
  double start_s{0.0};
  double ramp_s{0.0};
  double coulomb_scale{1.0};
  double static_scale{1.0};
  double sigma0_scale{1.0};
  double sigma1_scale{1.0};
  double sigma2_scale{1.0};
  double stribeck_velocity_scale{1.0};
  void Validate(const std::string& prefix = "drift") const;
};

/// The joint's mechanics: M θ̈ + C θ̇ + K(θ) + F(θ̇, z) + τ_load = sat(τ),
/// K(θ) = stiffness·θ + gravity·sin θ.
struct JointParams {
  double inertia_kg_m2{0.02};    // M
  double viscous_nm_s_rad{0.0};  // C (coupling/viscous term outside friction)
  double stiffness_nm_rad{0.0};  // K linear part
  double gravity_nm{0.0};        // K gravity part, m·g·l
  double torque_limit_nm{10.0};  // |τ| applied is limited to this
  int integration_substeps{10};  // plant sub-steps per servo period
  FrictionParams friction;
  /// Simulated-joint friction beyond `friction`'s equations (the mismatch
  /// joints); read from the same `friction:` section of a joint file.
  UnmodelledFrictionParams unmodelled_friction;
  EncoderParams encoder;
  void Validate(const std::string& prefix = "") const;
};

/// What the plant is doing at its current time: the simulation's own truth.
/// (wire::JointState is what a joint publishes: this, its encoder reading,
/// torques and fault flags.)
struct PlantState {
  double time_s{0.0};
  double position_rad{0.0};
  double velocity_rad_s{0.0};
  double bristle_state_rad{0.0};
  double friction_nm{0.0};        // friction over the last servo period's last sub-step
  double applied_torque_nm{0.0};  // after the torque limit
  double commanded_torque_nm{0.0};
  double load_torque_nm{0.0};
  bool torque_saturated{false};
};

/// The simulated joint. Step() integrates one servo period with the command
/// held (zero-order hold), in `integration_substeps` implicit sub-steps: the
/// sub-step of joint_dynamics.h (JointServoPeriod, the code the fits
/// differentiate) with the friction model's SolveSubstep. Deterministic for a
/// seed.
class JointPlant {
 public:
  /// Validates everything; throws ValidationError.
  JointPlant(const JointParams& joint, const LoadParams& load, std::vector<DriftEvent> drift,
             std::uint64_t seed);

  /// The encoder reading at the current time. Draws one noise sample (call it
  /// once per servo cycle).
  double MeasurePosition();

  /// Applies `commanded_torque_nm` for `servo_period_s` and advances time to
  /// t = k·Ts (k steps since Reset(); call with the same period every time).
  /// A non-finite command is treated as zero (the node rejects such commands
  /// before they get here; the plant never integrates a NaN).
  void Step(double commanded_torque_nm, double servo_period_s);

  const PlantState& state() const { return state_; }
  const FrictionParams& current_friction() const { return friction_->params(); }
  const JointParams& params() const { return joint_; }

  /// Back to rest at θ = 0, z = 0, t = 0, noise generator re-seeded.
  void Reset();

 private:
  void ApplyDrift(double time_s);
  /// Nominal friction moved `progress` ∈ [0, 1] of the way to event's scales.
  FrictionParams DriftedFriction(const DriftEvent& event, double progress) const;

  JointParams joint_;
  LoadParams load_;
  std::vector<DriftEvent> drift_;
  std::uint64_t seed_;
  std::unique_ptr<FrictionModel> friction_;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_;
  double constant_load_nm_{0.0};
  double brake_nm_{0.0};
  std::size_t next_load_step_{0};
  std::uint64_t cycles_{0};  // servo periods stepped since Reset()
  PlantState state_;
};

}  // namespace stiction::core
