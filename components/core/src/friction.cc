#include "stiction/core/friction.h"

#include <cmath>

#include "stiction/core/validate.h"

namespace stiction::core {

const char* FrictionModelName(FrictionModelType type) { return NameOf(kFrictionModelNames, type); }

void FrictionParams::Validate(const std::string& prefix) const {
  RequireNonNegative(JoinKey(prefix, "coulomb_nm"), coulomb_nm);
  RequireNonNegative(JoinKey(prefix, "sigma2_nm_s_rad"), sigma2_nm_s_rad);
  if (model == FrictionModelType::kCoulombViscous) {
    if (static_nm != coulomb_nm) {
      throw ValidationError(JoinKey(prefix, "static_nm"),
                            JoinKey(prefix, "static_nm") + " = " + FormatValue(static_nm) +
                                " must equal " + JoinKey(prefix, "coulomb_nm") + " = " +
                                FormatValue(coulomb_nm) + " for the coulomb-viscous model");
    }
    return;
  }
  RequireAtLeastField(JoinKey(prefix, "static_nm"), static_nm, JoinKey(prefix, "coulomb_nm"),
                      coulomb_nm);
  RequirePositive(JoinKey(prefix, "stribeck_velocity_rad_s"), stribeck_velocity_rad_s);
  if (!(static_nm > 0.0)) {
    // g(v) must stay positive: it divides in the bristle dynamics.
    throw ValidationError(
        JoinKey(prefix, "static_nm"),
        JoinKey(prefix, "static_nm") + " = " + FormatValue(static_nm) + " must be > 0");
  }
  if (model == FrictionModelType::kLuGre) {
    RequirePositive(JoinKey(prefix, "sigma0_nm_rad"), sigma0_nm_rad);
    RequireNonNegative(JoinKey(prefix, "sigma1_nm_s_rad"), sigma1_nm_s_rad);
    if (!(coulomb_nm > 0.0)) {
      throw ValidationError(JoinKey(prefix, "coulomb_nm"), JoinKey(prefix, "coulomb_nm") + " = " +
                                                               FormatValue(coulomb_nm) +
                                                               " must be > 0 for the lugre model");
    }
  }
}

FrictionCoefficients<double> FrictionParams::Coefficients() const {
  FrictionCoefficients<double> c;
  c.sigma0 = sigma0_nm_rad;
  c.sigma1 = sigma1_nm_s_rad;
  c.sigma2 = sigma2_nm_s_rad;
  c.coulomb = coulomb_nm;
  c.static_level = model == FrictionModelType::kCoulombViscous ? coulomb_nm : static_nm;
  c.stribeck_velocity = stribeck_velocity_rad_s > 0.0 ? stribeck_velocity_rad_s : 1.0;
  return c;
}

FrictionModel::FrictionModel(const FrictionParams& params)
    : params_(params), coefficients_(params.Coefficients()) {}

void FrictionModel::set_params(const FrictionParams& params) {
  params_ = params;
  coefficients_ = params.Coefficients();
}

namespace {

class LuGreModel final : public FrictionModel {
 public:
  explicit LuGreModel(const FrictionParams& params) : FrictionModel(params) {}

  double SolveSubstep(double a, double b, double velocity_rad_s, double h_s) override {
    // See LuGreImplicitSubstep (friction_equations.h): the same code runs
    // under ceres::Jet in the identification's simulation-error fits.
    return LuGreImplicitSubstep(coefficients_, a, b, velocity_rad_s, h_s, z_, friction_nm_);
  }

  double StepAtVelocity(double velocity_rad_s, double h_s) override {
    const double z_next = ImplicitBristleUpdate(coefficients_, velocity_rad_s, z_, h_s);
    const double z_rate = (z_next - z_) / h_s;
    z_ = z_next;
    friction_nm_ = LuGreFriction(coefficients_, velocity_rad_s, z_, z_rate);
    return friction_nm_;
  }

  double friction_nm() const override { return friction_nm_; }
  double bristle_state_rad() const override { return z_; }
  void set_bristle_state_rad(double z_rad) override { z_ = z_rad; }
  void Reset() override {
    z_ = 0.0;
    friction_nm_ = 0.0;
  }

 private:
  double z_{0.0};            // bristle deflection [rad]
  double friction_nm_{0.0};  // [N·m]
};

// Static friction F(v) = g(v) sgn(v) + σ2 v with the set-valued sign at v = 0:
// the joint sticks while the applied torque stays within the break-away level.
class StaticModel final : public FrictionModel {
 public:
  explicit StaticModel(const FrictionParams& params) : FrictionModel(params) {}

  double SolveSubstep(double a, double b_in, double velocity_rad_s, double /*h_s*/) override {
    const FrictionCoefficients<double>& c = coefficients_;
    // The level is taken at the start of the sub-step: Fs when stuck, so the
    // joint breaks away only when |b| exceeds the static level.
    const double level = StribeckLevel(c, velocity_rad_s);
    if (std::abs(b_in) <= level) {
      friction_nm_ = b_in;  // sticking: friction balances everything else
      return 0.0;
    }
    const double direction = b_in > 0.0 ? 1.0 : -1.0;
    const double v_next = (b_in - level * direction) / (a + c.sigma2);
    friction_nm_ = level * direction + c.sigma2 * v_next;
    return v_next;
  }

  double StepAtVelocity(double velocity_rad_s, double /*h_s*/) override {
    friction_nm_ = SteadyStateFriction(coefficients_, velocity_rad_s);
    return friction_nm_;
  }

  double friction_nm() const override { return friction_nm_; }
  void Reset() override { friction_nm_ = 0.0; }

 private:
  double friction_nm_{0.0};
};

}  // namespace

std::unique_ptr<FrictionModel> MakeFrictionModel(const FrictionParams& params) {
  params.Validate();
  if (params.model == FrictionModelType::kLuGre) return std::make_unique<LuGreModel>(params);
  return std::make_unique<StaticModel>(params);
}

}  // namespace stiction::core
