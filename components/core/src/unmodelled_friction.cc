#include "stiction/core/unmodelled_friction.h"

#include <algorithm>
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

void FrictionThermalParams::Validate(const std::string& prefix) const {
  RequirePositive(JoinKey(prefix, "thermal_resistance_k_w"), thermal_resistance_k_w);
  RequirePositive(JoinKey(prefix, "time_constant_s"), time_constant_s);
  RequireNonNegative(JoinKey(prefix, "coulomb_per_k"), coulomb_per_k);
  RequireNonNegative(JoinKey(prefix, "viscous_per_k"), viscous_per_k);
}

void MaxwellSlipParams::Validate(const std::string& prefix) const {
  if (elements.empty()) {
    throw ValidationError(JoinKey(prefix, "elements"),
                          JoinKey(prefix, "elements") + " must list at least one element");
  }
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const std::string key = prefix + ".elements[" + std::to_string(i) + "]";
    RequirePositive(JoinKey(key, "stiffness_nm_rad"), elements[i].stiffness_nm_rad);
    RequirePositive(JoinKey(key, "weight"), elements[i].weight);
    weight_sum += elements[i].weight;
  }
  if (!(std::abs(weight_sum - 1.0) <= 1e-9)) {
    throw ValidationError(JoinKey(prefix, "elements"),
                          JoinKey(prefix, "elements") + ": the weights sum to " +
                              FormatValue(weight_sum) + ", must sum to 1");
  }
  RequireNonNegative(JoinKey(prefix, "element_damping_nm_s_rad"), element_damping_nm_s_rad);
  RequirePositive(JoinKey(prefix, "slip_attraction_nm_s"), slip_attraction_nm_s);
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
  if (thermal) {
    const std::string key = JoinKey(prefix, "thermal");
    RequireLuGre(key, friction);
    thermal->Validate(key);
  }
  if (gms) {
    // The reader makes `model: gms` a Stribeck curve with elements.
    if (friction.model != FrictionModelType::kStribeck) {
      throw ValidationError(JoinKey(prefix, "model"),
                            JoinKey(prefix, "model") + ": gms elements need the stribeck curve");
    }
    gms->Validate(prefix);
  }
}

namespace {

// LuGre with the coefficients of each sub-step taken from the unmodelled
// behaviours, at the start of the sub-step: g(v)'s levels from the direction
// of motion (asymmetry); Fc, Fs and σ2 scaled by the temperature rise ΔT
// (thermal); Fc, Fs scaled by the ripple ρ(θ). The friction power F·v⁺ of the
// sub-step then advances ΔT exactly for the power held over it:
// ΔT⁺ = ΔT·e + R_th·P·(1 − e), e = exp(−h/τ_th). The solve is
// LuGreImplicitSubstep's (friction_equations.h) with those coefficients, so it
// keeps its stability: the relaxation rate σ0|v|/g(v) is taken at the start of
// the sub-step, and g stays > 0 (ρ > 0 and the exponentials are).
class UnmodelledLuGreModel final : public FrictionModel {
 public:
  UnmodelledLuGreModel(const FrictionParams& params, const UnmodelledFrictionParams& unmodelled)
      : FrictionModel(params), unmodelled_(unmodelled) {}

  double SolveSubstep(double a, double b, double velocity_rad_s, double h_s) override {
    const FrictionCoefficients<double> c = CoefficientsNow(velocity_rad_s);
    const double v_next = LuGreImplicitSubstep(c, a, b, velocity_rad_s, h_s, z_, friction_nm_);
    Heat(friction_nm_ * v_next, h_s);
    return v_next;
  }

  double StepAtVelocity(double velocity_rad_s, double h_s) override {
    const FrictionCoefficients<double> c = CoefficientsNow(velocity_rad_s);
    const double z_next = ImplicitBristleUpdate(c, velocity_rad_s, z_, h_s);
    const double z_rate = (z_next - z_) / h_s;
    z_ = z_next;
    friction_nm_ = LuGreFriction(c, velocity_rad_s, z_, z_rate);
    Heat(friction_nm_ * velocity_rad_s, h_s);
    return friction_nm_;
  }

  double temperature_rise_k() const override { return temperature_rise_k_; }
  void set_position_rad(double position_rad) override { position_rad_ = position_rad; }
  double friction_nm() const override { return friction_nm_; }
  double bristle_state_rad() const override { return z_; }
  void Reset() override {
    z_ = 0.0;
    friction_nm_ = 0.0;
    position_rad_ = 0.0;
    temperature_rise_k_ = 0.0;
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
    if (unmodelled_.thermal) {
      const FrictionThermalParams& t = *unmodelled_.thermal;
      const double level_scale = std::exp(-t.coulomb_per_k * temperature_rise_k_);
      c.coulomb *= level_scale;
      c.static_level *= level_scale;
      c.sigma2 *= std::exp(-t.viscous_per_k * temperature_rise_k_);
    }
    if (unmodelled_.ripple) {
      const double scale = unmodelled_.ripple->Scale(position_rad_);
      c.coulomb *= scale;
      c.static_level *= scale;
    }
    return c;
  }
  // Advances ΔT over h_s [s] with the friction power power_w [W] held.
  void Heat(double power_w, double h_s) {
    if (!unmodelled_.thermal) return;
    const FrictionThermalParams& t = *unmodelled_.thermal;
    const double decay = std::exp(-h_s / t.time_constant_s);
    temperature_rise_k_ =
        temperature_rise_k_ * decay + t.thermal_resistance_k_w * power_w * (1.0 - decay);
  }
  static double ScaleOf(double now, double nominal) { return nominal > 0.0 ? now / nominal : 1.0; }

  const FrictionParams nominal_{params_};  // the parameters drift scales from
  UnmodelledFrictionParams unmodelled_;
  double z_{0.0};                   // bristle deflection [rad]
  double friction_nm_{0.0};         // [N·m]
  double position_rad_{0.0};        // θ at the start of the sub-step [rad]
  double temperature_rise_k_{0.0};  // ΔT above ambient [K]
};

// GMS (see MaxwellSlipParams), each element a deflection δ_i (F_i = k_i δ_i)
// and a state: sticking, or slipping in direction d_i = ±1. Per sub-step,
// with s = s(v) at its start (as LuGre takes its relaxation rate there):
//   slipping: δ_i⁺ = (δ_i + h·d_i·C·α_i/k_i) / (1 + h·C/s), backward Euler of
//             dF_i/dt = d_i·C·(α_i − F_i/s), independent of the new velocity w;
//   sticking: δ_i⁺ = clamp(δ_i + h·w, ±α_i s/k_i), plus damping d_i (δ_i⁺ − δ_i)/h.
// Every F_i(w) is then non-decreasing and piecewise linear in w, so the
// momentum balance φ(w) = (a + σ2)·w + Σ F_i(w) − b = 0 has exactly one root,
// found between the breakpoints w = (±α_i s/k_i − δ_i)/h. Stable for any h.
// After it, a sticking element that reached its limit slips in the direction
// of w; a slipping element whose direction w reverses sticks (the switches
// lag one sub-step, as the relaxation rate does).
class MaxwellSlipModel final : public FrictionModel {
 public:
  MaxwellSlipModel(const FrictionParams& params, const MaxwellSlipParams& gms)
      : FrictionModel(params),
        gms_(gms),
        deflection_rad_(gms.elements.size(), 0.0),
        slip_direction_(gms.elements.size(), 0) {
    for (const MaxwellSlipElement& e : gms_.elements) total_stiffness_ += e.stiffness_nm_rad;
    breakpoints_.reserve(2 * gms_.elements.size());
  }

  double SolveSubstep(double a, double b, double velocity_rad_s, double h_s) override {
    const double level = StribeckLevel(coefficients_, velocity_rad_s);
    const double slope = a + coefficients_.sigma2;
    const auto residual = [&](double w) { return slope * w + ElementForce(w, level, h_s) - b; };
    breakpoints_.clear();
    for (std::size_t i = 0; i < deflection_rad_.size(); ++i) {
      if (slip_direction_[i] != 0) continue;  // no w in a slipping element's force
      const double limit = Limit(i, level);
      breakpoints_.push_back((-limit - deflection_rad_[i]) / h_s);
      breakpoints_.push_back((limit - deflection_rad_[i]) / h_s);
    }
    double w = 0.0;
    if (breakpoints_.empty()) {
      w = -residual(0.0) / slope;  // every element slipping: φ is linear
    } else {
      const auto [min_it, max_it] = std::minmax_element(breakpoints_.begin(), breakpoints_.end());
      const double lower = *min_it;
      const double upper = *max_it;
      const double r_lower = residual(lower);
      const double r_upper = residual(upper);
      if (r_lower >= 0.0) {
        w = lower - r_lower / slope;  // below every breakpoint φ has slope a + σ2
      } else if (r_upper <= 0.0) {
        w = upper - r_upper / slope;
      } else {
        // Bracket the root between consecutive breakpoints; φ is linear there.
        double lo = lower;
        double r_lo = r_lower;
        double hi = upper;
        double r_hi = r_upper;
        for (const double p : breakpoints_) {
          if (p <= lo || p >= hi) continue;
          const double r = residual(p);
          if (r <= 0.0) {
            lo = p;
            r_lo = r;
          } else {
            hi = p;
            r_hi = r;
          }
        }
        w = r_hi > r_lo ? lo - r_lo * (hi - lo) / (r_hi - r_lo) : lo;
      }
    }
    Commit(w, level, h_s);
    return w;
  }

  double StepAtVelocity(double velocity_rad_s, double h_s) override {
    Commit(velocity_rad_s, StribeckLevel(coefficients_, velocity_rad_s), h_s);
    return friction_nm_;
  }

  double friction_nm() const override { return friction_nm_; }
  void Reset() override {
    std::fill(deflection_rad_.begin(), deflection_rad_.end(), 0.0);
    std::fill(slip_direction_.begin(), slip_direction_.end(), 0);
    friction_nm_ = 0.0;
  }

 private:
  // Element i's deflection limit α_i s / k_i [rad] at sliding level s [N·m].
  double Limit(std::size_t i, double level) const {
    return gms_.elements[i].weight * level / gms_.elements[i].stiffness_nm_rad;
  }
  double Damping(std::size_t i) const {
    return gms_.element_damping_nm_s_rad * gms_.elements[i].stiffness_nm_rad / total_stiffness_;
  }
  double NextDeflection(std::size_t i, double w, double level, double h_s) const {
    const MaxwellSlipElement& e = gms_.elements[i];
    if (slip_direction_[i] != 0) {
      const double c = gms_.slip_attraction_nm_s;
      return (deflection_rad_[i] + h_s * slip_direction_[i] * c * e.weight / e.stiffness_nm_rad) /
             (1.0 + h_s * c / level);
    }
    const double limit = Limit(i, level);
    return std::clamp(deflection_rad_[i] + h_s * w, -limit, limit);
  }
  // Σ F_i at new velocity w [N·m].
  double ElementForce(double w, double level, double h_s) const {
    double force = 0.0;
    for (std::size_t i = 0; i < deflection_rad_.size(); ++i) {
      const double next = NextDeflection(i, w, level, h_s);
      force += gms_.elements[i].stiffness_nm_rad * next;
      if (slip_direction_[i] == 0) force += Damping(i) * (next - deflection_rad_[i]) / h_s;
    }
    return force;
  }
  void Commit(double w, double level, double h_s) {
    friction_nm_ = ElementForce(w, level, h_s) + coefficients_.sigma2 * w;
    for (std::size_t i = 0; i < deflection_rad_.size(); ++i) {
      const double next = NextDeflection(i, w, level, h_s);
      if (slip_direction_[i] == 0) {
        const double limit = Limit(i, level);
        if (next >= limit && w > 0.0) slip_direction_[i] = 1;
        if (next <= -limit && w < 0.0) slip_direction_[i] = -1;
      } else if (slip_direction_[i] * w <= 0.0) {
        slip_direction_[i] = 0;  // the motion reversed (or stopped): the element sticks
      }
      deflection_rad_[i] = next;
    }
  }

  MaxwellSlipParams gms_;
  double total_stiffness_{0.0};         // Σ k_i [N·m/rad]
  std::vector<double> deflection_rad_;  // δ_i [rad]
  std::vector<int> slip_direction_;     // d_i: 0 sticking, ±1 slipping that way
  std::vector<double> breakpoints_;     // scratch, sized once (no allocation per step)
  double friction_nm_{0.0};             // [N·m]
};

}  // namespace

std::unique_ptr<FrictionModel> MakeJointFrictionModel(const FrictionParams& friction,
                                                      const UnmodelledFrictionParams& unmodelled) {
  friction.Validate();
  unmodelled.Validate("friction", friction);
  if (unmodelled.empty()) return MakeFrictionModel(friction);
  if (unmodelled.gms) return std::make_unique<MaxwellSlipModel>(friction, *unmodelled.gms);
  return std::make_unique<UnmodelledLuGreModel>(friction, unmodelled);
}

}  // namespace stiction::core
