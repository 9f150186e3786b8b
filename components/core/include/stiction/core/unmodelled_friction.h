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

/// What the simulated joint's friction does beyond the fitted model's
/// equations. Empty: the plain model of FrictionParams.
struct UnmodelledFrictionParams {
  std::optional<NegativeDirectionLevels> negative_direction;

  bool empty() const { return !negative_direction; }
  /// `friction` is the section these modify; throws ValidationError naming
  /// `prefix.<field>` (prefix: "friction" of the joint).
  void Validate(const std::string& prefix, const FrictionParams& friction) const;
};

/// The joint's friction model: MakeFrictionModel(friction) when `unmodelled`
/// is empty, else the model with those behaviours. Validates both.
std::unique_ptr<FrictionModel> MakeJointFrictionModel(const FrictionParams& friction,
                                                      const UnmodelledFrictionParams& unmodelled);

}  // namespace stiction::core
