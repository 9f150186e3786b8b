#pragma once

// Friction behaviours of the SIMULATED joint that the fitted models (LuGre,
// Stribeck, coulomb-viscous; identification/) cannot represent exactly: the
// "truth" of the mismatch joints in config/joints/. They run in double in the
// plant only (JointPlant, through the FrictionModel interface); the fits and
// the model compensator's observer never see them, and the templated sub-step
// of joint_dynamics.h that the fits differentiate is unchanged.
//
// Each is read from the joint file's `friction:` section, next to the LuGre or
// Stribeck keys it modifies (config.cc, ReadJoint).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stiction/core/friction.h"

namespace stiction::core {

/// Asymmetric friction: the levels of g(v) for negative velocity, the
/// friction section's own Fc, Fs, vs being those of positive velocity.
///
///   g(v) = Fc± + (Fs± − Fc±)·exp(−(v/vs±)²),  ± = sgn(v)
///
/// in the LuGre bristle dynamics ż = v − σ0|v|z/g(v), F = σ0z + σ1ż + σ2v
/// (Canudas de Wit, Olsson, Åström, Lischinsky 1995, IEEE TAC 40(3), the
/// model's ż, g(v) and F equations), with g taken from the direction of motion.
struct NegativeDirectionLevels {
  double coulomb_nm{0.85};               // Fc− [N·m]
  double static_nm{1.2};                 // Fs− [N·m]
  double stribeck_velocity_rad_s{0.01};  // vs− [rad/s]
  void Validate(const std::string& prefix) const;
};

/// One harmonic of the friction ripple: a_k·cos(k·n·θ + φ_k).
struct RippleHarmonic {
  int order{1};           // k (multiple of the mesh order n)
  double amplitude{0.0};  // a_k, relative to the friction level [-]
  double phase_rad{0.0};  // φ_k [rad]
};

/// Position-dependent friction ripple of gear meshing: the mesh's normal load,
/// and with it the Coulomb and static levels, vary with the tooth position,
///
///   Fc(θ) = ρ(θ)·Fc,  Fs(θ) = ρ(θ)·Fs,  ρ(θ) = 1 + Σ_k a_k cos(k·n·θ + φ_k)
///
/// with n the mesh order (tooth engagements per joint revolution); σ0, σ1, σ2
/// do not change. Friction that repeats with position at the gear's harmonics
/// is what Armstrong-Hélouvry, Dupont, Canudas de Wit 1994 (Automatica
/// 30(7), Sec. 2, "position dependence") report on geared robot joints; the
/// Fourier form in θ is this project's. It multiplies friction and so
/// vanishes at rest with no load: it is not cogging, the conservative
/// torque of a motor's magnets, which adds τ_cog(θ) whatever the velocity
/// and belongs with K(θ), not with friction.
struct FrictionRipple {
  int mesh_order{1};  // n: ripple periods per joint revolution
  std::vector<RippleHarmonic> harmonics;
  /// ρ(θ) [-].
  double Scale(double position_rad) const;
  void Validate(const std::string& prefix) const;
};

/// What the simulated joint's friction does beyond the fitted model's
/// equations. Empty: the plain model of FrictionParams.
struct UnmodelledFrictionParams {
  std::optional<NegativeDirectionLevels> negative_direction;
  std::optional<FrictionRipple> ripple;

  bool empty() const { return !negative_direction && !ripple; }
  /// `friction` is the section these modify; throws ValidationError naming
  /// `prefix.<field>` (prefix: "friction" of the joint).
  void Validate(const std::string& prefix, const FrictionParams& friction) const;
};

/// The joint's friction model: MakeFrictionModel(friction) when `unmodelled`
/// is empty, else the model with those behaviours. Validates both.
std::unique_ptr<FrictionModel> MakeJointFrictionModel(const FrictionParams& friction,
                                                      const UnmodelledFrictionParams& unmodelled);

}  // namespace stiction::core
