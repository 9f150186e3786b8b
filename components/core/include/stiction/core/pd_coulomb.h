#pragma once

#include <string>

#include "stiction/core/compensator.h"

namespace stiction::core {

/// PD plus Coulomb feedforward (config/compensators/pd_coulomb.yaml).
struct PdCoulombParams {
  FeedbackParams feedback;                // kv, Λ and the ė filter, as for pd
  double coulomb_nm{0.0};                 // F̂c [N·m], e.g. the fitted static map's Fc
  double velocity_smoothing_rad_s{0.01};  // ε [rad/s]: the tanh's width around θ̇d = 0
  /// Throws ValidationError naming `prefix.<field>`.
  void Validate(const std::string& prefix = "") const;
};

/// The friction compensation that robot drivers ship (i2rt's, UR's
/// FrictionModelController without its viscous term):
///   τ = kv·r + F̂c·tanh(θ̇d/ε),
/// r = ė + Λe from FilteredError (the pd lane's law), plus a Coulomb
/// feedforward on the desired velocity. θ̇d, not a measured velocity: the
/// feedback is position only, and the reference is smooth and known ahead;
/// tanh instead of sgn so that the feedforward does not chatter where θ̇d
/// crosses zero. It has no model of break-away (Fs > Fc), of the Stribeck dip
/// or of presliding: the gap the fitted LuGre model and the SRWNN close.
class PdCoulombCompensator final : public Compensator {
 public:
  static constexpr const char* kType = "pd-coulomb";
  using Params = PdCoulombParams;
  static void ValidateParams(const Params& params, const std::string& prefix) {
    params.Validate(prefix);
  }

  /// Validates; throws ValidationError.
  explicit PdCoulombCompensator(const PdCoulombParams& params);
  ControlOutput Update(const ControlInput& input, double servo_period_s) override;
  void Reset() override;
  const char* type() const override { return kType; }

 private:
  PdCoulombParams params_;
  FilteredError error_;
};

}  // namespace stiction::core
