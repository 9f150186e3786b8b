#include "stiction/identification/twin.h"

#include <cstdio>

#include "stiction/core/errors.h"

namespace stiction::identification {

std::string TwinJointYaml(const FitResult& result, const TwinOptions& options) {
  if (!result.usable) {
    throw core::ConfigError("--joint-out: the fit is not usable: " + result.failure);
  }
  if (!(options.torque_limit_nm > 0.0)) {
    throw core::ConfigError("--joint-out needs the drive's torque limit: give --torque-limit-nm");
  }
  const ParameterEstimate* fitted = result.Find("inertia_kg_m2");
  if (fitted == nullptr && !options.inertia_kg_m2) {
    throw core::ConfigError(
        "--joint-out needs the inertia: fit lugre (with presliding or trajectory data) or give "
        "--inertia-kg-m2");
  }
  const double inertia = fitted ? fitted->estimate : *options.inertia_kg_m2;
  const auto number = [](double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof(buffer), "%.10g", v);
    return std::string(buffer);
  };
  // The friction section exactly as fitted.yaml has it.
  const std::string fitted_yaml = FittedYaml(result);
  const std::size_t begin = fitted_yaml.find("friction:\n");
  const std::size_t end = fitted_yaml.find("\nfit:\n");
  const std::string friction = fitted_yaml.substr(begin, end + 1 - begin);

  std::string y =
      "# Digital twin written by `stiction fit --joint-out` (identification/twin.h), usable as\n"
      "# any scenario's joint:. Fitted from:\n";
  for (const std::string& file : result.data_files) y += "#   " + file + "\n";
  y += "# Not identified by this fit, written as 0: viscous C (it shows up in sigma2),\n"
       "# stiffness K and gravity. The torque limit is the one given.\n";
  y += "inertia_kg_m2: " + number(inertia) + (fitted ? "" : "  # given") + "\n";
  y += "viscous_nm_s_rad: 0.0\nstiffness_nm_rad: 0.0\ngravity_nm: 0.0\n";
  y += "torque_limit_nm: " + number(options.torque_limit_nm) + "\n";
  y += "integration_substeps: " + std::to_string(options.integration_substeps) + "\n";
  y += friction;
  y += "encoder:\n  counts_per_rev: " + std::to_string(options.counts_per_rev) +
       (options.counts_per_rev > 0 ? "  # from the log\n" : "  # unknown: ideal\n");
  y += "  noise_std_rad: 0.0  # not estimated\n";
  return y;
}

}  // namespace stiction::identification
