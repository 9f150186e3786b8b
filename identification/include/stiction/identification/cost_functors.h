#pragma once

// Ceres cost functors of the friction fits. Each is templated on the scalar and
// evaluates the friction equations of core (friction_equations.h), so Ceres
// autodiff (ceres::Jet) differentiates the very code the simulator runs.
//
// Positivity is kept by log-parameters: the fitted vector holds logarithms,
// and Fs ≥ Fc by writing Fs = Fc + exp(·).
//   static block (4): [ln Fc, ln(Fs − Fc), ln vs, ln σ2]   (stribeck, lugre)
//   static block (2): [ln Fc, ln σ2]                      (coulomb-viscous)
//   dynamic block (3): [ln σ0, ln σ1, ln M]               (lugre)
//   joint block (4):   [C, K, G, L]  (natural: viscous C [N·m·s/rad],
//                      stiffness K [N·m/rad], gravity G [N·m], constant
//                      load L [N·m]; any may be held, see FitOptions)
//
// The joint block enters the sweep's steady-state balance and, through
// core::JointServoPeriod (joint_dynamics.h), the simulated runs: the fit
// integrates the plant's own sub-step.

#include <ceres/ceres.h>

#include <cmath>
#include <utility>
#include <vector>

#include "stiction/core/friction_equations.h"
#include "stiction/core/joint_dynamics.h"

namespace stiction::identification {

/// The entries of the parameter blocks above, by name.
struct StaticBlock {
  static constexpr int kLogCoulomb = 0;           // ln Fc
  static constexpr int kLogStaticExcess = 1;      // ln(Fs − Fc)
  static constexpr int kLogStribeckVelocity = 2;  // ln vs
  static constexpr int kLogSigma2 = 3;            // ln σ2
  static constexpr int kSize = 4;
  /// The coulomb-viscous block [ln Fc, ln σ2]: kLogCoulomb, then this.
  static constexpr int kCoulombViscousLogSigma2 = 1;
  static constexpr int kCoulombViscousSize = 2;
};
struct DynamicBlock {
  static constexpr int kLogSigma0 = 0;   // ln σ0
  static constexpr int kLogSigma1 = 1;   // ln σ1
  static constexpr int kLogInertia = 2;  // ln M
  static constexpr int kSize = 3;
};
struct JointBlock {
  static constexpr int kViscous = 0;    // C [N·m·s/rad]
  static constexpr int kStiffness = 1;  // K [N·m/rad]
  static constexpr int kGravity = 2;    // G [N·m]
  static constexpr int kLoad = 3;       // L [N·m]
  static constexpr int kSize = 4;
};

/// Coefficients from the 4-entry static block (σ0, σ1 left at zero).
template <typename T>
core::FrictionCoefficients<T> StribeckFromLog(const T* log_static) {
  using std::exp;
  core::FrictionCoefficients<T> c;
  c.coulomb = exp(log_static[StaticBlock::kLogCoulomb]);
  c.static_level = c.coulomb + exp(log_static[StaticBlock::kLogStaticExcess]);
  c.stribeck_velocity = exp(log_static[StaticBlock::kLogStribeckVelocity]);
  c.sigma2 = exp(log_static[StaticBlock::kLogSigma2]);
  return c;
}

/// The plateau's mean torque outside friction, from the joint block:
///   C·v + K·mean(θm) + G·mean(sin θm) + L                        [N·m]
/// (the steady state of core::JointServoPeriod's balance: θ̈ = 0 on a
/// plateau, and the spring and gravity terms are linear in θ and sin θ, so
/// their plateau means are exact).
struct PlateauLoad {
  double velocity_rad_s{0.0};
  double mean_position_rad{0.0};  // mean θm over the settled part
  double mean_sin_position{0.0};  // mean sin θm over the settled part
  template <typename T>
  T Torque(const T* joint) const {
    return joint[JointBlock::kViscous] * T(velocity_rad_s) +
           joint[JointBlock::kStiffness] * T(mean_position_rad) +
           joint[JointBlock::kGravity] * T(mean_sin_position) + joint[JointBlock::kLoad];
  }
};

/// One velocity-sweep plateau against the Coulomb + viscous curve:
///   r = τ̄ − (Fc·sgn(v) + σ2·v) − (C·v + K·θ̄ + G·mean sin θ + L)     [N·m]
/// τ̄ the mean applied torque over the plateau's settled part, v its speed.
class CoulombViscousSweepResidual {
 public:
  CoulombViscousSweepResidual(const PlateauLoad& plateau, double mean_torque_nm)
      : plateau_(plateau), mean_torque_nm_(mean_torque_nm) {}

  template <typename T>
  bool operator()(const T* log_static, const T* joint, T* residual) const {
    using std::exp;
    core::FrictionCoefficients<T> c;
    c.coulomb = exp(log_static[StaticBlock::kLogCoulomb]);
    c.static_level = c.coulomb;
    c.stribeck_velocity = T(1);
    c.sigma2 = exp(log_static[StaticBlock::kCoulombViscousLogSigma2]);
    residual[0] = T(mean_torque_nm_) - core::SteadyStateFriction(c, T(plateau_.velocity_rad_s)) -
                  plateau_.Torque(joint);
    return true;
  }

  static ceres::CostFunction* Create(const PlateauLoad& plateau, double mean_torque_nm) {
    return new ceres::AutoDiffCostFunction<CoulombViscousSweepResidual, 1,
                                           StaticBlock::kCoulombViscousSize, JointBlock::kSize>(
        new CoulombViscousSweepResidual(plateau, mean_torque_nm));
  }

 private:
  const PlateauLoad plateau_;
  const double mean_torque_nm_;
};

/// One velocity-sweep plateau against the Stribeck curve (the steady state of
/// LuGre):
///   r = τ̄ − (g(v)·sgn(v) + σ2·v) − (C·v + K·θ̄ + G·mean sin θ + L)   [N·m]
///   g(v) = Fc + (Fs − Fc)·exp(−(v/vs)²)
class StribeckSweepResidual {
 public:
  StribeckSweepResidual(const PlateauLoad& plateau, double mean_torque_nm)
      : plateau_(plateau), mean_torque_nm_(mean_torque_nm) {}

  template <typename T>
  bool operator()(const T* log_static, const T* joint, T* residual) const {
    const core::FrictionCoefficients<T> c = StribeckFromLog(log_static);
    residual[0] = T(mean_torque_nm_) - core::SteadyStateFriction(c, T(plateau_.velocity_rad_s)) -
                  plateau_.Torque(joint);
    return true;
  }

  static ceres::CostFunction* Create(const PlateauLoad& plateau, double mean_torque_nm) {
    return new ceres::AutoDiffCostFunction<StribeckSweepResidual, 1, StaticBlock::kSize,
                                           JointBlock::kSize>(
        new StribeckSweepResidual(plateau, mean_torque_nm));
  }

 private:
  const PlateauLoad plateau_;
  const double mean_torque_nm_;
};

/// Simulation error of a recorded run under LuGre friction: the joint
/// M·θ̈ + C·θ̇ + K·θ + G·sin θ + L = τ − F(θ̇, z) is driven from rest
/// (θ(0) = θm(0), θ̇ = z = 0) by the recorded applied torque τ_k, held over
/// [t_k, t_k+1] and integrated in `substeps` implicit sub-steps per sample by
/// the plant's own code (core::JointServoPeriod with
/// core::LuGreImplicitSubstep), and
///   r_k = (θm(t_k) − θ̂(t_k)) / position_scale_rad       k = 0..N−1  [-]
/// with θm the encoder reading.
///
/// observer_bandwidth_hz = 0: pure output (simulation) error, open loop. Right
/// for presliding runs (open-loop torque below break-away, where the joint is
/// held by its bristles).
/// observer_bandwidth_hz > 0: prediction error. Before each sample is
/// integrated, the innovation e_k = θm_k − θ̂_k corrects the simulated
/// position and velocity with the fixed gains of a double-integrator
/// observer whose two poles sit at exp(−2π·bandwidth·Ts) (output injection;
/// the bristle state is not corrected). A closed-loop trajectory needs it:
/// where the loop's torque ramps through break-away the open-loop joint is
/// unstable (the Stribeck dip is negative damping), so an open-loop replay of
/// the torque diverges from the record at every reversal even with the true
/// parameters (µm jumps from 1e-16 rad differences on the nominal joint),
/// which leaves the output error non-smooth and full of wrong minima. With
/// the true parameters and noise-free data the innovation is still zero.
///
/// Parameter blocks: the static block (4), the dynamic block (3) and the
/// joint block (4); any may be held constant (the two-stage fit holds the static block, fitted to
/// the sweep). Presliding runs expose σ0 (quasi-static stiffness of the
/// hysteresis) and σ1, M (the damped bristle mode after the torque steps);
/// trajectories σ0, σ1 and M through the reversals and the accelerations.
class LuGreSimulationResidual {
 public:
  LuGreSimulationResidual(std::vector<double> applied_torque_nm,
                          std::vector<double> measured_position_rad,
                          std::vector<double> sample_period_s, int substeps,
                          double position_scale_rad, double observer_bandwidth_hz,
                          bool extrapolate = false)
      : applied_torque_nm_(std::move(applied_torque_nm)),
        measured_position_rad_(std::move(measured_position_rad)),
        sample_period_s_(std::move(sample_period_s)),
        substeps_(substeps),
        position_scale_rad_(position_scale_rad),
        observer_bandwidth_hz_(observer_bandwidth_hz),
        extrapolate_(extrapolate) {}

  template <typename T>
  bool operator()(const T* log_static, const T* log_dynamic, const T* joint_terms,
                  T* residual) const {
    using std::isfinite;
    Simulate(log_static, log_dynamic, joint_terms, residual, static_cast<T*>(nullptr));
    return isfinite(residual[measured_position_rad_.size() - 1]);
  }

  /// The residuals r_k (see the class comment) and, if `friction_nm` is not
  /// null, the simulated friction at the end of each sample's hold [N·m]
  /// (F̂_0 = 0). With `extrapolate`, the simulated joint is the Richardson
  /// extrapolation 2·x(2n) − x(n) of two copies of the plant's integration,
  /// one in n = `substeps` and one in 2n sub-steps per sample: the sub-step
  /// is first order in h, so the extrapolation removes the leading O(h) error
  /// (the numerical damping of the implicit sub-steps) and its estimates
  /// approach the continuous-time parameters as O(h²). Both copies see the
  /// same observer correction, computed from the extrapolated position.
  template <typename T>
  void Simulate(const T* log_static, const T* log_dynamic, const T* joint_terms, T* residual,
                T* friction_nm) const {
    using std::exp;
    core::FrictionCoefficients<T> c = StribeckFromLog(log_static);
    c.sigma0 = exp(log_dynamic[DynamicBlock::kLogSigma0]);
    c.sigma1 = exp(log_dynamic[DynamicBlock::kLogSigma1]);
    core::JointCoefficients<T> joint;
    joint.inertia = exp(log_dynamic[DynamicBlock::kLogInertia]);
    joint.viscous = joint_terms[JointBlock::kViscous];
    joint.stiffness = joint_terms[JointBlock::kStiffness];
    joint.gravity = joint_terms[JointBlock::kGravity];
    core::LoadCoefficients<T> load;
    load.constant = joint_terms[JointBlock::kLoad];
    struct Joint {
      T theta;
      T velocity{0.0};
      T bristle{0.0};
      T friction{0.0};
    };
    Joint coarse{T(measured_position_rad_.front())};
    Joint fine = coarse;
    const auto combine = [this](const T& x_coarse, const T& x_fine) {
      return extrapolate_ ? T(2) * x_fine - x_coarse : x_coarse;
    };
    const auto step = [&](Joint& j, std::size_t k, int substeps) {
      core::JointServoPeriod(
          joint, load, T(applied_torque_nm_[k]), sample_period_s_[k], substeps, j.theta, j.velocity,
          [&](const T& a, const T& b, const T& v, const T& h) {
            return core::LuGreImplicitSubstep(c, a, b, v, h, j.bristle, j.friction);
          });
    };
    const std::size_t n = measured_position_rad_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const T innovation = T(measured_position_rad_[k]) - combine(coarse.theta, fine.theta);
      residual[k] = innovation / T(position_scale_rad_);
      if (friction_nm != nullptr) friction_nm[k] = combine(coarse.friction, fine.friction);
      if (k + 1 == n) break;
      if (observer_bandwidth_hz_ > 0.0) {
        // Gains [l1, l2] placing both poles of the sampled double integrator
        // at p: l1 = 2 − 2p on θ, l2 = (1 − p)²/Ts on θ̇. θ takes l1 − Ts·l2
        // here because it integrates the corrected θ̇ below.
        const double ts = sample_period_s_[k];
        constexpr double kTwoPi = 6.283185307179586;
        const double p = std::exp(-kTwoPi * observer_bandwidth_hz_ * ts);
        const double l2 = (1.0 - p) * (1.0 - p) / ts;
        for (Joint* j : {&coarse, &fine}) {
          j->theta += T(2.0 - 2.0 * p - ts * l2) * innovation;
          j->velocity += T(l2) * innovation;
        }
      }
      step(coarse, k, substeps_);
      if (extrapolate_) step(fine, k, 2 * substeps_);
    }
  }

  /// The residual count is the number of samples.
  static ceres::CostFunction* Create(std::vector<double> applied_torque_nm,
                                     std::vector<double> measured_position_rad,
                                     std::vector<double> sample_period_s, int substeps,
                                     double position_scale_rad, double observer_bandwidth_hz,
                                     bool extrapolate = false) {
    const int n = static_cast<int>(measured_position_rad.size());
    return new ceres::AutoDiffCostFunction<LuGreSimulationResidual, ceres::DYNAMIC,
                                           StaticBlock::kSize, DynamicBlock::kSize,
                                           JointBlock::kSize>(
        new LuGreSimulationResidual(std::move(applied_torque_nm), std::move(measured_position_rad),
                                    std::move(sample_period_s), substeps, position_scale_rad,
                                    observer_bandwidth_hz, extrapolate),
        n);
  }

 private:
  const std::vector<double> applied_torque_nm_;      // τ_k [N·m]
  const std::vector<double> measured_position_rad_;  // θm_k [rad]
  const std::vector<double> sample_period_s_;        // t_k+1 − t_k [s]
  const int substeps_;
  const double position_scale_rad_;     // residual unit [rad]
  const double observer_bandwidth_hz_;  // 0: open loop (output error)
  const bool extrapolate_;              // Richardson: 2·x(2n) − x(n)
};

}  // namespace stiction::identification
