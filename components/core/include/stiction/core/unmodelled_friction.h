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

/// Temperature dependence: a first-order (one-capacity) thermal state of the
/// joint, the rise ΔT above ambient, heated by the friction power and cooled
/// to ambient through one thermal resistance,
///
///   τ_th·dΔT/dt = R_th·P − ΔT,  P = F·v,  τ_th = R_th·C_th
///   Fc, Fs ← Fc, Fs·exp(−α_c·ΔT),  σ2 ← σ2·exp(−α_v·ΔT)
///
/// The viscous term follows the lubricant's viscosity, exponential in
/// temperature (Reynolds 1886, μ = μ0·exp(−β(T − T0))); the Coulomb and
/// static levels fall more weakly, as measured on robot joints by Bittencourt
/// and Gunnarsson 2012 (ASME J. Dyn. Sys. Meas. Control 134(5)), whose
/// friction falls with temperature at every speed. The joint starts at
/// ambient (ΔT = 0) and, at a steady power, ΔT settles below R_th·P_cold:
/// warming lowers P. F·v includes the bristles' reversible spring power,
/// which averages out over τ_th.
struct FrictionThermalParams {
  double thermal_resistance_k_w{15.0};  // R_th: steady rise per watt [K/W]
  double time_constant_s{240.0};        // τ_th = R_th·C_th [s]
  double coulomb_per_k{0.004};          // α_c [1/K]
  double viscous_per_k{0.03};           // α_v [1/K]
  void Validate(const std::string& prefix) const;
};

/// One elementary slip element of the Generalized Maxwell-Slip model.
struct MaxwellSlipElement {
  double stiffness_nm_rad{1000.0};  // k_i [N·m/rad]
  double weight{0.25};              // α_i: its share of s(v); Σ α_i = 1 [-]
};

/// Generalized Maxwell-Slip friction (GMS; Al-Bender, Lampaert, Swevers 2005,
/// IEEE TAC 50(11)): N elementary spring–slider elements in parallel, each
/// with its own stiffness k_i and its share α_i of the sliding level s(v),
///
///   F = Σ_i F_i + σ2·v,  s(v) = Fc + (Fs − Fc)·exp(−(v/vs)²)
///   stick:  dF_i/dt = k_i·v, until |F_i| reaches α_i·s(v); then it slips
///   slip:   dF_i/dt = sgn(v)·C·(α_i − F_i/s(v)), until v changes sign
///
/// (the paper's two state equations; C the attraction rate). The element
/// damping d_i·dδ_i/dt of a sticking element, d_i = element_damping·k_i/Σk
/// (LuGre's σ1, shared in proportion to the stiffness), is this project's
/// addition: undamped, presliding rings at √(Σk/M). The result is presliding
/// hysteresis with non-local memory (return-point memory, wiping out of
/// inner loops), which LuGre's single state cannot reproduce; sliding settles
/// on the Stribeck curve, which the fits can. Fc, Fs, vs, σ2 are the friction
/// section's.
struct MaxwellSlipParams {
  std::vector<MaxwellSlipElement> elements;
  double element_damping_nm_s_rad{2.0};  // Σ d_i [N·m·s/rad]
  double slip_attraction_nm_s{20.0};     // C: slipping F_i follow α_i s(v) at C/s(v) [N·m/s]
  void Validate(const std::string& prefix) const;
};

/// A joint file's `friction.model`: the fitted models' names and `gms`,
/// which exists for simulated joints only (its sliding curve is the Stribeck
/// one: FrictionParams.model = stribeck, with UnmodelledFrictionParams.gms).
enum class JointFrictionModelType { kLuGre, kStribeck, kCoulombViscous, kGms };
inline constexpr EnumName<JointFrictionModelType> kJointFrictionModelNames[] = {
    {JointFrictionModelType::kLuGre, "lugre"},
    {JointFrictionModelType::kStribeck, "stribeck"},
    {JointFrictionModelType::kCoulombViscous, "coulomb-viscous"},
    {JointFrictionModelType::kGms, "gms"},
};

/// What the simulated joint's friction does beyond the fitted model's
/// equations. Empty: the plain model of FrictionParams.
struct UnmodelledFrictionParams {
  std::optional<NegativeDirectionLevels> negative_direction;
  std::optional<FrictionRipple> ripple;
  std::optional<MaxwellSlipParams> gms;  // replaces the model's presliding
  std::optional<FrictionThermalParams> thermal;

  bool empty() const { return !negative_direction && !ripple && !gms && !thermal; }
  /// `friction` is the section these modify; throws ValidationError naming
  /// `prefix.<field>` (prefix: "friction" of the joint).
  void Validate(const std::string& prefix, const FrictionParams& friction) const;
};

/// The joint's friction model: MakeFrictionModel(friction) when `unmodelled`
/// is empty, else the model with those behaviours. Validates both.
std::unique_ptr<FrictionModel> MakeJointFrictionModel(const FrictionParams& friction,
                                                      const UnmodelledFrictionParams& unmodelled);

}  // namespace stiction::core
