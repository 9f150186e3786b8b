#include "stiction/config/compensator_registry.h"

#include <algorithm>
#include <stdexcept>

#include "stiction/config/config_readers.h"
#include "stiction/config/config_writers.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::TunedMark;

// Each kind's reader, in src/compensators/<kind>_config.cc.
CompensatorKind PdKind();
CompensatorKind PdCoulombKind();
CompensatorKind ModelKind();
CompensatorKind SrwnnKind();
CompensatorKind TorqueProfileKind();

const std::vector<CompensatorKind>& RegisteredCompensators() {
  static const std::vector<CompensatorKind> kinds = {
      PdKind(), PdCoulombKind(), ModelKind(), SrwnnKind(), TorqueProfileKind(),
  };
  return kinds;
}

const CompensatorKind* FindCompensatorKind(const std::string& name) {
  const std::vector<CompensatorKind>& kinds = RegisteredCompensators();
  const auto it = std::find_if(kinds.begin(), kinds.end(),
                               [&](const CompensatorKind& kind) { return name == kind.name; });
  return it == kinds.end() ? nullptr : &*it;
}

std::string CompensatorNames(bool feedback_control_only) {
  std::string names;
  for (const CompensatorKind& kind : RegisteredCompensators()) {
    if (feedback_control_only && !kind.feedback_control) continue;
    names += (names.empty() ? "" : ", ") + std::string(kind.name);
  }
  return names;
}

CompensatorParams ReadCompensator(StrictMap map) {
  const std::string type = map.String("type");
  const CompensatorKind* kind = FindCompensatorKind(type);
  if (kind == nullptr) {
    map.context().Fail(map.context().line_of_key[map.Key("type")],
                       map.Key("type") + " = '" + type + "' must be one of: " + CompensatorNames());
  }
  CompensatorParams params = kind->read(map);
  if (map.Has("tuned")) {
    StrictMap tuned = map.PresentSection("tuned");
    TunedMark mark;
    mark.by = tuned.String("by");
    const std::vector<std::pair<const char*, std::string>> objectives = {{"peak", "peak"},
                                                                         {"rms", "rms"}};
    mark.objective = tuned.Choice("objective", objectives);
    mark.objective_value_rad = tuned.Number("objective_value_rad");
    tuned.Finish();
    params.tuned = mark;
  }
  map.Finish();
  return params;
}

std::string CompensatorYaml(const CompensatorParams& params, const std::string& directory) {
  const CompensatorKind* kind = FindCompensatorKind(params.type);
  if (kind == nullptr || kind->write == nullptr) {
    throw std::invalid_argument("a '" + params.type + "' compensator cannot be written to a file");
  }
  std::string out = "type: " + params.type + "\n";
  if (params.tuned) {
    out +=
        "tuned:\n"
        "  by: " +
        params.tuned->by + "\n" + "  objective: " + params.tuned->objective + "\n" +
        "  objective_value_rad: " + YamlNumber(params.tuned->objective_value_rad) + "\n";
  }
  return out + kind->write(params, directory);
}

}  // namespace stiction::config
