#include "stiction/config/config_readers.h"
#include "stiction/config/config_writers.h"
#include "stiction/core/compensator.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::TorqueProfileCompensator;
using core::TorqueProfileParams;

CompensatorKind TorqueProfileKind() {
  return {TorqueProfileCompensator::kType,
          "open-loop presliding torque profile (identification; no feedback)",
          false,
          "",
          [](StrictMap& map) {
            StrictMap profile = map.Section("torque_profile");
            TorqueProfileParams p;
            p.peak_torque_nm = profile.Number("peak_torque_nm");
            p.ramp_rate_nm_s = profile.Number("ramp_rate_nm_s");
            p.step_torque_nm = profile.Number("step_torque_nm");
            p.step_hold_s = profile.Number("step_hold_s");
            p.rest_s = profile.Number("rest_s");
            profile.Finish();
            return CompensatorParams::Of<TorqueProfileCompensator>(p);
          },
          [](const CompensatorParams& params, const std::string&) {
            const TorqueProfileParams& p = params.Get<TorqueProfileCompensator>();
            return "torque_profile:\n"
                   "  peak_torque_nm: " +
                   YamlNumber(p.peak_torque_nm) + "\n" +
                   "  ramp_rate_nm_s: " + YamlNumber(p.ramp_rate_nm_s) + "\n" +
                   "  step_torque_nm: " + YamlNumber(p.step_torque_nm) + "\n" +
                   "  step_hold_s: " + YamlNumber(p.step_hold_s) + "\n" +
                   "  rest_s: " + YamlNumber(p.rest_s) + "\n";
          }};
}

}  // namespace stiction::config
