#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "stiction/core/compensator.h"

namespace stiction::core {

class StrictMap;

/// The settings of one compensator, of whichever kind (internal: see
/// CompensatorParams::Of).
class CompensatorSettings {
 public:
  virtual ~CompensatorSettings() = default;
  virtual void Validate(const std::string& prefix) const = 0;
  virtual std::unique_ptr<Compensator> Make() const = 0;
};

/// The settings of compensator class C: its `C::Params`, validated by
/// `C::ValidateParams(params, prefix)` and built by `C(params)`.
template <class C>
class SettingsOf final : public CompensatorSettings {
 public:
  explicit SettingsOf(typename C::Params params) : params_(std::move(params)) {}
  void Validate(const std::string& prefix) const override { C::ValidateParams(params_, prefix); }
  std::unique_ptr<Compensator> Make() const override { return std::make_unique<C>(params_); }
  const typename C::Params& params() const { return params_; }

 private:
  typename C::Params params_;
};

/// How a compensator file was tuned (its `tuned:` map, written by `stiction
/// tune`): reports show such a lane as tuned, so that nobody takes it for a
/// shipped or the paper's configuration.
struct TunedMark {
  std::string by;                   // what tuned it: "stiction tune"
  std::string objective;            // "peak" | "rms": the tracking-error figure minimised
  double objective_value_rad{0.0};  // its value on the scenario it was tuned on
};

/// The configuration of one compensator, as loaded from
/// config/compensators/*.yaml or an inline `compensator:` map: the registered
/// kind's name and its settings. Immutable once made; copies share the
/// settings. Empty (no type) when default-constructed.
struct CompensatorParams {
  std::string type;  // a registered name: "pd", "srwnn", ... (RegisteredCompensators)
  std::shared_ptr<const CompensatorSettings> settings;
  /// Set when the file carries a `tuned:` map (TunedMark); empty otherwise.
  std::optional<TunedMark> tuned;

  /// The configuration of compensator class C (C::kType, C::Params).
  template <class C>
  static CompensatorParams Of(typename C::Params params) {
    return {C::kType, std::make_shared<SettingsOf<C>>(std::move(params)), std::nullopt};
  }
  /// This configuration's settings if it is one of class C, else null.
  template <class C>
  const typename C::Params* Find() const {
    const auto* typed = dynamic_cast<const SettingsOf<C>*>(settings.get());
    return typed == nullptr ? nullptr : &typed->params();
  }
  /// The same; std::logic_error if it is not one of class C.
  template <class C>
  const typename C::Params& Get() const {
    const typename C::Params* params = Find<C>();
    if (params == nullptr) {
      throw std::logic_error("compensator '" + type + "' is not a " + C::kType);
    }
    return *params;
  }
  /// ValidationError naming the first bad field (under `prefix`).
  void Validate(const std::string& prefix = "") const;
};

/// Validates and builds the compensator.
std::unique_ptr<Compensator> MakeCompensator(const CompensatorParams& params);

/// One kind of compensator that config files can name (`type: NAME`).
/// A new compensator is its own files (the class, with `kType`, `Params`,
/// `ValidateParams`; its config reader returning this) and one line in
/// RegisteredCompensators() (compensator_registry.cc).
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
  CompensatorParams (*read)(StrictMap& map);
  /// The keys `read` takes, as YAML text in the shape of the shipped files
  /// (after `type:`; paths relative to `directory`, where the file will be).
  /// Null: this kind cannot be written (nor tuned).
  std::string (*write)(const CompensatorParams& params, const std::string& directory);
};

/// A compensator file's YAML text: `type:`, the `tuned:` map if set, then the
/// kind's keys (CompensatorKind::write), in the shape of config/compensators/
/// so that LoadCompensatorFile reads it back to the same parameters.
/// `directory`: where the file will be written (paths in it are relative to
/// it). std::invalid_argument if the kind has no writer.
std::string CompensatorYaml(const CompensatorParams& params, const std::string& directory);

/// Every compensator kind, in the order the docs and --help list them.
const std::vector<CompensatorKind>& RegisteredCompensators();
/// The kind named `name`, or null.
const CompensatorKind* FindCompensatorKind(const std::string& name);
/// "pd, srwnn, ...": the registered names (only feedback controllers if asked).
std::string CompensatorNames(bool feedback_control_only = false);

}  // namespace stiction::core
