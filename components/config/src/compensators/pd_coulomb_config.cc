#include "stiction/config/config_readers.h"
#include "stiction/core/pd_coulomb.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::PdCoulombCompensator;
using core::PdCoulombParams;

CompensatorKind PdCoulombKind() {
  return {PdCoulombCompensator::kType,
          "PD plus Coulomb feedforward: tau = kv*r + Fc*tanh(theta_d_dot/eps)",
          true,
          "pd_coulomb.yaml",
          [](StrictMap& map) {
            PdCoulombParams p;
            p.feedback = ReadFeedback(map.Section("feedback"));
            p.coulomb_nm = map.Number("coulomb_nm");
            p.velocity_smoothing_rad_s =
                map.Number("velocity_smoothing_rad_s", p.velocity_smoothing_rad_s);
            return CompensatorParams::Of<PdCoulombCompensator>(p);
          },
          nullptr};
}

}  // namespace stiction::config
