#pragma once

// The digital twin of a fitted drive (`stiction fit --joint-out joint.yaml`):
// a complete joint file that any scenario can use as `joint:`.

#include <optional>
#include <string>

#include "stiction/identification/fit.h"

namespace stiction::identification {

struct TwinOptions {
  double torque_limit_nm{0.0};  // the drive's, given by the user (> 0)
  long counts_per_rev{0};       // encoder resolution; 0: ideal (unknown)
  /// The inertia when the fit has none (static models) [kg·m²].
  std::optional<double> inertia_kg_m2;
  /// The fit's parameters are continuous-time (FitOptions::
  /// richardson_extrapolation): the twin integrates finely, 10 µs sub-steps
  /// at a 1 ms servo period.
  int integration_substeps{100};
};

/// The joint YAML: inertia (the fit's, or options.inertia_kg_m2), the joint
/// terms the fit estimated or was given (viscous C, stiffness K, gravity G,
/// with their standard errors as comments; a fitted K or C below zero but
/// within 3 standard errors is written as 0 and says so), the fitted friction
/// (the `friction:` section of FittedYaml, verbatim), the given torque limit
/// and encoder resolution. A fitted constant load is a scenario's, not the
/// joint's: it is named in a comment. The text loads with
/// config::LoadJointFile. Throws core::ConfigError when the result is not
/// usable or K or C came out negative beyond their error;
/// core::ValidationError whose key() is the field of `options`
/// ("inertia_kg_m2", "torque_limit_nm") when there is no inertia or the torque
/// limit is not positive.
std::string TwinJointYaml(const FitResult& result, const TwinOptions& options);

}  // namespace stiction::identification
