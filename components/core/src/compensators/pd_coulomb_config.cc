#include "stiction/core/config_readers.h"
#include "stiction/core/pd_coulomb.h"

namespace stiction::core {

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

}  // namespace stiction::core
