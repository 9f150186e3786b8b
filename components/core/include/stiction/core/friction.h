#pragma once

#include <memory>
#include <string>

#include "stiction/core/enum_names.h"
#include "stiction/core/friction_equations.h"

namespace stiction::core {

enum class FrictionModelType { kLuGre, kStribeck, kCoulombViscous };
/// `model:` of a friction map (and `stiction fit --model`).
inline constexpr EnumName<FrictionModelType> kFrictionModelNames[] = {
    {FrictionModelType::kLuGre, "lugre"},
    {FrictionModelType::kStribeck, "stribeck"},
    {FrictionModelType::kCoulombViscous, "coulomb-viscous"},
};

/// "lugre", "stribeck", "coulomb-viscous".
const char* FrictionModelName(FrictionModelType type);

/// Validated friction parameters. For coulomb-viscous, static_nm equals
/// coulomb_nm; sigma0/sigma1 are used by LuGre only.
struct FrictionParams {
  FrictionModelType model{FrictionModelType::kLuGre};
  double sigma0_nm_rad{2000.0};          // σ0 bristle stiffness [N·m/rad]
  double sigma1_nm_s_rad{2.0};           // σ1 bristle damping [N·m·s/rad]
  double sigma2_nm_s_rad{0.3};           // σ2 viscous friction [N·m·s/rad]
  double coulomb_nm{0.85};               // Fc [N·m]
  double static_nm{1.2};                 // Fs [N·m]
  double stribeck_velocity_rad_s{0.01};  // vs [rad/s]

  /// Throws ValidationError naming `prefix.<field>`, the value and the bound.
  void Validate(const std::string& prefix = "friction") const;
  FrictionCoefficients<double> Coefficients() const;
};

/// One friction model of the joint, with its internal state (the LuGre bristle
/// deflection z; none for static models).
///
/// The plant integrates friction implicitly: each sub-step solves the momentum
/// balance  a·v⁺ = b − F(v⁺)  for the new velocity v⁺, where a = M/h + C and
/// b = M·v/h + (all non-friction torques). Each model solves it in the way that
/// stays stable for its own stiffness: LuGre linearly in v⁺ with the backward-
/// Euler bristle update; static models with the set-valued sign (the joint
/// sticks when |b| does not exceed the break-away level).
class FrictionModel {
 public:
  virtual ~FrictionModel() = default;

  /// Solves a·v⁺ = b − F(v⁺) over the sub-step h_s [s], given the velocity at
  /// the start of the sub-step, commits the state and returns v⁺ [rad/s].
  virtual double SolveSubstep(double a, double b, double velocity_rad_s, double h_s) = 0;

  /// Advances the state over h_s with the velocity imposed (velocity-driven
  /// experiments, observers) and returns the friction at the end [N·m].
  virtual double StepAtVelocity(double velocity_rad_s, double h_s) = 0;

  /// The joint position at the start of the coming sub-step or step [rad],
  /// for position-dependent friction (unmodelled_friction.h); the plant sets
  /// it before every sub-step. The other models ignore it.
  virtual void set_position_rad(double /*position_rad*/) {}

  /// Friction torque of the last sub-step [N·m].
  virtual double friction_nm() const = 0;
  /// LuGre bristle deflection z [rad]; 0 for models without one.
  virtual double bristle_state_rad() const { return 0.0; }
  /// Sets z [rad] (an observer forecasting from its current state, in a second
  /// model of the same parameters); models without one ignore it.
  virtual void set_bristle_state_rad(double /*z_rad*/) {}
  /// Temperature rise above ambient ΔT [K] of a model with a thermal state
  /// (unmodelled_friction.h); 0 for the others.
  virtual double temperature_rise_k() const { return 0.0; }
  virtual void Reset() = 0;

  /// Replaces the parameters, keeping the state (friction drift during a run).
  void set_params(const FrictionParams& params);
  const FrictionParams& params() const { return params_; }

 protected:
  explicit FrictionModel(const FrictionParams& params);
  FrictionParams params_;
  FrictionCoefficients<double> coefficients_;
};

/// Makes the model named by params.model. Validates params first.
std::unique_ptr<FrictionModel> MakeFrictionModel(const FrictionParams& params);

}  // namespace stiction::core
