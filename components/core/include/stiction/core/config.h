#pragma once

#include <cstdint>
#include <string>

#include "stiction/core/compensator_factory.h"
#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"

namespace stiction::core {

/// Strict YAML loading of the config files in config/. Every loader throws
/// ConfigError with a one-line message "FILE:LINE: KEY = VALUE must be ..." on:
/// a missing or unreadable file, a YAML syntax error, an unknown or duplicated
/// key, a value of the wrong type, a non-finite or out-of-range value, or a
/// missing required key. Keys with a documented default may be left out.
/// Nothing is clamped or ignored.

/// config/joints/*.yaml (see nominal.yaml for the keys).
JointParams LoadJointFile(const std::string& path);

/// config/compensators/*.yaml: `type: pd`, `type: srwnn` or `type: model`
/// (keys feedback, inertia_kg_m2, observer: lugre|static, observer_substeps
/// (default 10), and friction_file — a fitted.yaml, relative to the file that
/// names it — or an inline friction: map).
CompensatorParams LoadCompensatorFile(const std::string& path);

/// A friction file as `stiction fit` writes it (fitted.yaml): `friction:` with
/// the keys of a joint file's friction section, and an optional `fit:` map of
/// metadata that is accepted (it must be a map) and not interpreted.
FrictionParams LoadFrictionFile(const std::string& path);

/// config/scenarios/*.yaml. `joint:` and each lane's `compensator:` are either
/// a path (relative to the scenario file) or an inline map. The result is
/// validated as a whole.
ScenarioParams LoadScenarioFile(const std::string& path);

/// The YAML text of scenario `path` (loaded and validated first; throws
/// ConfigError like LoadScenarioFile) made independent of where it lives: the
/// `joint:` and lane `compensator:` file references become absolute paths;
/// a non-empty `joint_file` replaces `joint:`, and `seed` replaces `seed:`.
/// For running a scenario from another directory (`stiction excite` over DDS
/// writes the one it runs into its output directory).
std::string RebasedScenarioYaml(const std::string& path, const std::string& joint_file,
                                std::uint64_t seed);

}  // namespace stiction::core
