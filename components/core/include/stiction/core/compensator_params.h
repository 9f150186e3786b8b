#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "stiction/core/compensator.h"

namespace stiction::core {

// A compensator's configuration as a value: which kind (its class's kType) and
// its validated settings. The kinds that config files can name, and their
// YAML readers and writers, are registered in stiction::config
// (stiction/config/compensator_registry.h); the core knows only the classes.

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
  std::string type;  // the class's kType: "pd", "srwnn", ... (config files name it `type:`)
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

}  // namespace stiction::core
