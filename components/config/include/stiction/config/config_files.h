#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stiction/core/compensator_params.h"
#include "stiction/core/errors.h"
#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"

namespace stiction::config {

/// Where fitted friction files (`stiction fit --out`) live when nothing else
/// is said: relative to the working directory. scripts/identify.sh writes here.
inline constexpr const char* kDefaultFitDir = "out/identification";
/// The environment variable that names the fit directory.
inline constexpr const char* kFitDirEnvironmentVariable = "STICTION_FIT_DIR";

/// The fit directory: `given` (the command line's --fit-dir) if not empty, else
/// $STICTION_FIT_DIR if set and not empty, else kDefaultFitDir.
std::string FitDirectory(const std::string& given = "");

/// What the loaders need besides the file itself.
struct ConfigOptions {
  /// Where a compensator's `fit: NAME` is looked up (NAME relative to it).
  /// The default is FitDirectory() at construction (environment, else
  /// kDefaultFitDir).
  std::string fit_dir{FitDirectory()};
};

/// A compensator names a fitted friction file that does not exist (yet): the
/// identification has not been run, or the fit directory is another one.
/// `fit_file()` is the path that was looked for.
class MissingFitError : public core::ConfigError {
 public:
  MissingFitError(const std::string& message, std::string fit_file)
      : core::ConfigError(message), fit_file_(std::move(fit_file)) {}
  const std::string& fit_file() const { return fit_file_; }

 private:
  std::string fit_file_;
};

/// `relative` resolved against the directory of `base_file` (a file that
/// names it); an absolute `relative` is returned as it is.
std::string ResolveRelativeTo(const std::string& base_file, const std::string& relative);

/// Strict YAML loading of the config files in config/. Every loader throws
/// ConfigError with a one-line message "FILE:LINE: KEY = VALUE must be ..." on:
/// a missing or unreadable file, a YAML syntax error, an unknown or duplicated
/// key, a value of the wrong type, a non-finite or out-of-range value, or a
/// missing required key. Keys with a documented default may be left out.
/// Nothing is clamped or ignored.

/// config/joints/*.yaml (see nominal.yaml for the keys).
core::JointParams LoadJointFile(const std::string& path);

/// config/compensators/*.yaml: `type: pd`, `type: srwnn` or `type: model`
/// (keys feedback, inertia_kg_m2, observer: lugre|static, observer_substeps
/// (default 10), and exactly one of: `fit: NAME` — a fitted.yaml in the fit
/// directory (options.fit_dir / NAME) —, `friction_file: PATH` — a fitted.yaml
/// relative to the file that names it —, or an inline `friction:` map).
/// A fitted file that does not exist throws MissingFitError.
core::CompensatorParams LoadCompensatorFile(const std::string& path,
                                            const ConfigOptions& options = {});

/// A friction file as `stiction fit` writes it (fitted.yaml): `friction:` with
/// the keys of a joint file's friction section, and an optional `fit:` map of
/// metadata that is accepted (it must be a map) and not interpreted.
core::FrictionParams LoadFrictionFile(const std::string& path);

/// A lane LoadScenarioFile left out because its compensator's fitted friction
/// file does not exist; `error` says which file and where it is named.
struct LeftOutLane {
  std::string lane;
  MissingFitError error;
};

/// config/scenarios/*.yaml. `joint:` and each lane's `compensator:` are either
/// a path (relative to the scenario file) or an inline map. A lane may have a
/// `joint:` of its own (path or inline map, as the scenario's; the scenario's
/// `encoder:` replaces its encoder too) and a `trajectory:` of its own: a full
/// trajectory map (with `type:`), or, without `type:`, a partial override whose
/// keys (those of the scenario trajectory's type, e.g. `phase_rad`,
/// `amplitude_rad`) replace the scenario trajectory's. Every lane's
/// LaneSpec::joint/trajectory is filled (the scenario's by default). The result
/// is validated as a whole. A lane whose fitted friction file is missing throws
/// MissingFitError, or, if `left_out` is given, is left out of the result and
/// listed there (if that leaves no lane, the first lane's error is thrown).
core::ScenarioParams LoadScenarioFile(const std::string& path, const ConfigOptions& options = {},
                                      std::vector<LeftOutLane>* left_out = nullptr);

/// The YAML text of scenario `path` (loaded and validated first; throws
/// ConfigError like LoadScenarioFile) made independent of where it lives: the
/// `joint:` and lane `compensator:` file references, and the `friction_file:`
/// of an inline compensator, become absolute paths (`fit:` names stay: they
/// are relative to the fit directory, not to the file), and so do lanes'
/// `joint:` files; a non-empty `joint_file` replaces the scenario's `joint:`
/// (lanes with a joint of their own keep it), and `seed` replaces `seed:`. For running a
/// scenario from another directory (`stiction excite` over DDS writes the one
/// it runs into its output directory).
std::string RebasedScenarioYaml(const std::string& path, const std::string& joint_file,
                                std::uint64_t seed, const ConfigOptions& options = {});

}  // namespace stiction::config
