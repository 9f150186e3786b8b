#include "stiction/core/unmodelled_friction.h"

#include <cmath>

#include "stiction/core/errors.h"
#include "stiction/core/validate.h"

namespace stiction::core {

void NegativeDirectionLevels::Validate(const std::string& prefix) const {
  if (!(coulomb_nm > 0.0)) {
    throw ValidationError(
        JoinKey(prefix, "coulomb_nm"),
        JoinKey(prefix, "coulomb_nm") + " = " + FormatValue(coulomb_nm) + " must be > 0");
  }
  RequireAtLeastField(JoinKey(prefix, "static_nm"), static_nm, JoinKey(prefix, "coulomb_nm"),
                      coulomb_nm);
  RequirePositive(JoinKey(prefix, "stribeck_velocity_rad_s"), stribeck_velocity_rad_s);
}

double FrictionRipple::Scale(double position_rad) const {
  double scale = 1.0;
  for (const RippleHarmonic& h : harmonics) {
    scale += h.amplitude * std::cos(h.order * mesh_order * position_rad + h.phase_rad);
  }
  return scale;
}

void FrictionRipple::Validate(const std::string& prefix) const {
  if (mesh_order < 1) {
    throw ValidationError(
        JoinKey(prefix, "mesh_order"),
        JoinKey(prefix, "mesh_order") + " = " + std::to_string(mesh_order) + " must be >= 1");
  }
  if (harmonics.empty()) {
    throw ValidationError(JoinKey(prefix, "harmonics"),
                          JoinKey(prefix, "harmonics") + " must list at least one harmonic");
  }
  double amplitude_sum = 0.0;
  for (std::size_t i = 0; i < harmonics.size(); ++i) {
    const std::string key = prefix + ".harmonics[" + std::to_string(i) + "]";
    if (harmonics[i].order < 1) {
      throw ValidationError(
          JoinKey(key, "order"),
          JoinKey(key, "order") + " = " + std::to_string(harmonics[i].order) + " must be >= 1");
    }
    RequireNonNegative(JoinKey(key, "amplitude"), harmonics[i].amplitude);
    RequireFinite(JoinKey(key, "phase_rad"), harmonics[i].phase_rad);
    amplitude_sum += harmonics[i].amplitude;
  }
  if (!(amplitude_sum < 1.0)) {
    // ρ(θ) ≥ 1 − Σ a_k must stay > 0: g(v) divides in the bristle dynamics.
    throw ValidationError(JoinKey(prefix, "harmonics"),
                          JoinKey(prefix, "harmonics") + ": the amplitudes sum to " +
                              FormatValue(amplitude_sum) + ", must be < 1 (friction stays > 0)");
  }
}

namespace {

// The behaviours need the LuGre bristle state they modify.
void RequireLuGre(const std::string& key, const FrictionParams& friction) {
  if (friction.model != FrictionModelType::kLuGre) {
    throw ValidationError(key, key + " needs friction model lugre, not " +
                                   std::string(FrictionModelName(friction.model)));
  }
}

}  // namespace

void UnmodelledFrictionParams::Validate(const std::string& prefix,
                                        const FrictionParams& friction) const {
  if (negative_direction) {
    const std::string key = JoinKey(prefix, "negative_direction");
    RequireLuGre(key, friction);
    negative_direction->Validate(key);
  }
  if (ripple) {
    const std::string key = JoinKey(prefix, "ripple");
    RequireLuGre(key, friction);
    ripple->Validate(key);
  }
}

namespace {

// LuGre with the coefficients of each sub-step taken from the unmodelled
// behaviours: g(v)'s levels from the direction of motion (asymmetry), scaled
// by the ripple ρ(θ) at the position of the start of the sub-step. The
// solve is LuGreImplicitSubstep's (friction_equations.h) with those
// coefficients, so it keeps its stability: the relaxation rate σ0|v|/g(v) is
// taken at the start of the sub-step and g stays > 0.
class UnmodelledLuGreModel final : public FrictionModel {
 public:
  UnmodelledLuGreModel(const FrictionParams& params, const UnmodelledFrictionParams& unmodelled)
      : FrictionModel(params), unmodelled_(unmodelled) {}

  double SolveSubstep(double a, double b, double velocity_rad_s, double h_s) override {
    const FrictionCoefficients<double> c = CoefficientsNow(velocity_rad_s);
    return LuGreImplicitSubstep(c, a, b, velocity_rad_s, h_s, z_, friction_nm_);
  }

  double StepAtVelocity(double velocity_rad_s, double h_s) override {
    const FrictionCoefficients<double> c = CoefficientsNow(velocity_rad_s);
    const double z_next = ImplicitBristleUpdate(c, velocity_rad_s, z_, h_s);
    const double z_rate = (z_next - z_) / h_s;
    z_ = z_next;
    friction_nm_ = LuGreFriction(c, velocity_rad_s, z_, z_rate);
    return friction_nm_;
  }

  void set_position_rad(double position_rad) override { position_rad_ = position_rad; }
  double friction_nm() const override { return friction_nm_; }
  double bristle_state_rad() const override { return z_; }
  void Reset() override {
    z_ = 0.0;
    friction_nm_ = 0.0;
    position_rad_ = 0.0;
  }

 private:
  // The coefficients at velocity v [rad/s] (the start of the sub-step).
  FrictionCoefficients<double> CoefficientsNow(double velocity_rad_s) const {
    FrictionCoefficients<double> c = coefficients_;
    if (unmodelled_.negative_direction && velocity_rad_s < 0.0) {
      // Drift scales the positive levels; the negative ones follow by the same factor.
      const NegativeDirectionLevels& n = *unmodelled_.negative_direction;
      c.coulomb = n.coulomb_nm * ScaleOf(params_.coulomb_nm, nominal_.coulomb_nm);
      c.static_level = n.static_nm * ScaleOf(params_.static_nm, nominal_.static_nm);
      c.stribeck_velocity = n.stribeck_velocity_rad_s * ScaleOf(params_.stribeck_velocity_rad_s,
                                                                nominal_.stribeck_velocity_rad_s);
    }
    if (unmodelled_.ripple) {
      const double scale = unmodelled_.ripple->Scale(position_rad_);
      c.coulomb *= scale;
      c.static_level *= scale;
    }
    return c;
  }
  static double ScaleOf(double now, double nominal) { return nominal > 0.0 ? now / nominal : 1.0; }

  const FrictionParams nominal_{params_};  // the parameters drift scales from
  UnmodelledFrictionParams unmodelled_;
  double z_{0.0};             // bristle deflection [rad]
  double friction_nm_{0.0};   // [N·m]
  double position_rad_{0.0};  // θ at the start of the sub-step [rad]
};

}  // namespace

std::unique_ptr<FrictionModel> MakeJointFrictionModel(const FrictionParams& friction,
                                                      const UnmodelledFrictionParams& unmodelled) {
  friction.Validate();
  unmodelled.Validate("friction", friction);
  if (unmodelled.empty()) return MakeFrictionModel(friction);
  return std::make_unique<UnmodelledLuGreModel>(friction, unmodelled);
}

}  // namespace stiction::core
