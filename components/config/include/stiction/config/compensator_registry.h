#pragma once

#include <string>
#include <vector>

#include "stiction/core/compensator_params.h"

namespace stiction::config {

class StrictMap;

/// One kind of compensator that config files can name (`type: NAME`).
/// A new compensator is its own files — the class in stiction::core (with
/// `kType`, `Params`, `ValidateParams`), its reader and writer here in
/// src/compensators/<kind>_config.cc returning this — and one line in
/// RegisteredCompensators() (compensator_registry.cc). The core holds no list
/// of kinds: a core::CompensatorParams is made from the class
/// (CompensatorParams::Of<C>), so the physics never depends on YAML.
struct CompensatorKind {
  const char* name;     // `type:` in config files; the class's kType
  const char* summary;  // one line: the control law, for --help and the README
  /// A closed-loop compensator that `stiction control` can run (not an
  /// open-loop identification profile).
  bool feedback_control;
  /// config/compensators/ file `stiction control --compensator NAME` uses for
  /// a lane that is not in the scenario ("": none, the lane must be named).
  const char* default_file;
  /// Reads the keys of a compensator map other than `type` (the caller
  /// finishes the map).
  core::CompensatorParams (*read)(StrictMap& map);
  /// The keys `read` takes, as YAML text in the shape of the shipped files
  /// (after `type:`; paths relative to `directory`, where the file will be).
  /// Null: this kind cannot be written (nor tuned).
  std::string (*write)(const core::CompensatorParams& params, const std::string& directory);
};

/// A compensator file's YAML text: `type:`, the `tuned:` map if set, then the
/// kind's keys (CompensatorKind::write), in the shape of config/compensators/
/// so that LoadCompensatorFile reads it back to the same parameters.
/// `directory`: where the file will be written (paths in it are relative to
/// it). std::invalid_argument if the kind has no writer.
std::string CompensatorYaml(const core::CompensatorParams& params, const std::string& directory);

/// Every compensator kind, in the order the docs and --help list them.
const std::vector<CompensatorKind>& RegisteredCompensators();
/// The kind named `name`, or null.
const CompensatorKind* FindCompensatorKind(const std::string& name);
/// "pd, srwnn, ...": the registered names (only feedback controllers if asked).
std::string CompensatorNames(bool feedback_control_only = false);

}  // namespace stiction::config
