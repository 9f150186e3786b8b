#include "stiction/identification/twin.h"

#include "stiction/config/config_writers.h"
#include "stiction/core/errors.h"

namespace stiction::identification {

std::string TwinJointYaml(const FitResult& result, const TwinOptions& options) {
  if (!result.usable) {
    throw core::ConfigError("joint twin: the fit is not usable: " + result.failure);
  }
  if (!(options.torque_limit_nm > 0.0)) {
    throw core::ValidationError("torque_limit_nm",
                                "joint twin: needs the drive's torque limit: give torque_limit_nm");
  }
  const ParameterEstimate* fitted = result.Find("inertia_kg_m2");
  if (fitted == nullptr && !options.inertia_kg_m2) {
    throw core::ValidationError(
        "inertia_kg_m2",
        "joint twin: needs the inertia: fit lugre (with presliding or trajectory data) or give "
        "inertia_kg_m2");
  }
  const double inertia = fitted ? fitted->estimate : *options.inertia_kg_m2;
  // The friction section exactly as fitted.yaml has it.
  const std::string fitted_yaml = FittedYaml(result);
  const std::size_t begin = fitted_yaml.find("friction:\n");
  const std::size_t end = fitted_yaml.find("\nfit:\n");
  const std::string friction = fitted_yaml.substr(begin, end + 1 - begin);

  std::string y =
      "# Digital twin written by `stiction fit --joint-out` (identification/twin.h), usable as\n"
      "# any scenario's joint:. Fitted from:\n";
  for (const std::string& file : result.data_files) y += "#   " + file + "\n";
  // The joint terms the fit estimated (or was given). A stiffness below zero
  // within its error is a zero stiffness seen through noise; a clearly
  // negative one is no joint a joint file can hold.
  std::string terms;
  for (const char* name : {"viscous_nm_s_rad", "stiffness_nm_rad", "gravity_nm"}) {
    const ParameterEstimate* p = result.Find(name);
    double value = p ? p->estimate : 0.0;
    std::string note = p == nullptr      ? "  # not in this fit"
                       : p->held()       ? "  # " + p->stage
                       : p->identifiable ? "  # fitted, ± " + config::YamlNumber(p->standard_error)
                                         : "  # fitted, not identifiable";
    if (value < 0.0 && std::string(name) != "gravity_nm") {
      if (!(p->identifiable && -value <= 3.0 * p->standard_error)) {
        throw core::ConfigError("joint twin: the fitted " + std::string(name) + " = " +
                                config::YamlNumber(value) +
                                " is negative beyond its error: not a joint");
      }
      note = "  # fitted " + config::YamlNumber(value) + " ± " +
             config::YamlNumber(p->standard_error) + ": zero within 3 standard errors";
      value = 0.0;
    }
    terms += std::string(name) + ": " + config::YamlNumber(value) + note + "\n";
  }
  if (result.Find("viscous_nm_s_rad") && result.Find("viscous_nm_s_rad")->estimate == 0.0) {
    y += "# viscous C was held at 0: the joint's whole viscous damping is in sigma2.\n";
  }
  const ParameterEstimate* load = result.Find("load_nm");
  if (load != nullptr && load->estimate != 0.0) {
    y += "# The logs show a constant load torque of " + config::YamlNumber(load->estimate) +
         (load->identifiable ? " ± " + config::YamlNumber(load->standard_error) : std::string()) +
         " N·m: a scenario's load (load: {constant_nm: ...}), not the joint's.\n";
  }
  y += "# The torque limit is the one given.\n";
  y += "inertia_kg_m2: " + config::YamlNumber(inertia) + (fitted ? "" : "  # given") + "\n";
  y += terms;
  y += "torque_limit_nm: " + config::YamlNumber(options.torque_limit_nm) + "\n";
  y += "integration_substeps: " + std::to_string(options.integration_substeps) + "\n";
  y += friction;
  y += "encoder:\n  counts_per_rev: " + std::to_string(options.counts_per_rev) +
       (options.counts_per_rev > 0 ? "  # from the log\n" : "  # unknown: ideal\n");
  y += "  noise_std_rad: 0.0  # not estimated\n";
  return y;
}

}  // namespace stiction::identification
