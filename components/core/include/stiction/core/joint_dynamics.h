#pragma once

// The joint's mechanics over one servo period, written once and templated on
// the scalar: JointPlant (joint.cc) runs it in double, the identification's
// simulation-error fits (identification/cost_functors.h) differentiate the
// very same code with ceres::Jet. Only arithmetic, comparisons, sin and tanh
// are used, all of which ceres::Jet provides.
//
//   M θ̈ + C θ̇ + K θ + G sin θ + τ_load(θ̇) + F(θ̇, z) = τ          [N·m]
//   τ_load(θ̇) = L + B·tanh(θ̇ / vb)
//
// τ held over the period (zero-order hold), integrated in `substeps` implicit
// sub-steps of h = Ts/substeps: the momentum balance
//   (M/h + C) v⁺ = M v/h + τ − K θ − G sin θ − τ_load(v⁺) − F(v⁺)
// with the brake linearly implicit, τ_load(v⁺) ≈ τ_load(v) + τ_load'(v)(v⁺ − v)
// (it is stiff near v = 0: slope B/vb), solved for v⁺ by the friction model's
// sub-step (e.g. LuGreImplicitSubstep, friction_equations.h), then
// θ⁺ = θ + h·v⁺ (semi-implicit Euler).

#include <cmath>

namespace stiction::core {

/// The joint's coefficients outside friction.
template <typename T>
struct JointCoefficients {
  T inertia{};    // M [kg·m²]
  T viscous{};    // C [N·m·s/rad]
  T stiffness{};  // K [N·m/rad]
  T gravity{};    // G = m·g·l [N·m]
};

/// The external load torque τ_load(v) = L + B·tanh(v / vb), opposing motion.
template <typename T>
struct LoadCoefficients {
  T constant{};                  // L [N·m]
  double brake{0.0};             // B [N·m]
  double brake_smoothing{1e-3};  // vb [rad/s]
};

/// τ_load(v) [N·m].
template <typename T>
T LoadTorque(const LoadCoefficients<T>& load, const T& velocity) {
  using std::tanh;
  if (load.brake == 0.0) return load.constant;
  return load.constant + load.brake * tanh(velocity / load.brake_smoothing);
}

/// dτ_load/dv [N·m·s/rad].
template <typename T>
T LoadSlope(const LoadCoefficients<T>& load, const T& velocity) {
  using std::tanh;
  if (load.brake == 0.0) return T(0);
  const T t = tanh(velocity / load.brake_smoothing);
  return load.brake * (T(1) - t * t) / load.brake_smoothing;
}

/// Integrates one servo period of `servo_period_s` with `applied_torque`
/// held, in `substeps` implicit sub-steps (see the header comment), updating
/// `position` θ [rad] and `velocity` θ̇ [rad/s]. `friction_substep(a, b, v, h)`
/// solves a·v⁺ = b − F(v⁺) for v⁺ and advances the friction model's own state
/// (the bristle state of LuGre). G sin θ is left out when G is exactly 0.
template <typename T, typename FrictionSubstep>
void JointServoPeriod(const JointCoefficients<T>& joint, const LoadCoefficients<T>& load,
                      const T& applied_torque, double servo_period_s, int substeps, T& position,
                      T& velocity, FrictionSubstep&& friction_substep) {
  using std::sin;
  const T h_s = T(servo_period_s / substeps);
  const T m_over_h = joint.inertia / h_s;
  const T a = m_over_h + joint.viscous;
  for (int i = 0; i < substeps; ++i) {
    const T load_slope = LoadSlope(load, velocity);
    T spring = joint.stiffness * position;
    if (joint.gravity != T(0)) spring += joint.gravity * sin(position);
    const T b = m_over_h * velocity + applied_torque - spring - LoadTorque(load, velocity) +
                load_slope * velocity;
    velocity = friction_substep(a + load_slope, b, velocity, h_s);
    position += h_s * velocity;
  }
}

}  // namespace stiction::core
