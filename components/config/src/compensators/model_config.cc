#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "stiction/config/config_files.h"
#include "stiction/config/config_readers.h"
#include "stiction/config/config_writers.h"
#include "stiction/core/model_compensator.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::FrictionObserverType;
using core::kFrictionObserverNames;
using core::ModelCompensator;
using core::ModelCompensatorParams;

namespace {

// The fitted friction file `path`, named by `key` at `line`, which must exist.
[[noreturn]] void FailMissingFit(const YamlFileContext& context, int line, const std::string& key,
                                 const std::string& value, const std::string& path,
                                 const std::string& where) {
  throw MissingFitError(context.file + ":" + std::to_string(line) + ": " + key + " = '" + value +
                            "': the fitted friction file " + path + " does not exist yet (" +
                            where + ")",
                        path);
}

// type: model. The friction is `fit` (a fitted.yaml in the fit directory),
// `friction_file` (a fitted.yaml, relative to the file being read) or an
// inline `friction:` map: exactly one of them.
ModelCompensatorParams ReadModel(StrictMap& map) {
  ModelCompensatorParams p;
  p.feedback = ReadFeedback(map.Section("feedback"));
  p.inertia_kg_m2 = map.Number("inertia_kg_m2");
  p.observer = map.Choice("observer", kFrictionObserverNames);
  p.observer_substeps = static_cast<int>(map.Integer("observer_substeps", 10));
  const std::vector<std::string> sources = {"fit", "friction_file", "friction"};
  std::vector<std::string> given;
  for (const std::string& key : sources) {
    if (map.Has(key)) given.push_back(key);
  }
  if (given.size() != 1) {
    const int line = given.empty() ? map.context().line_of_key[map.Key("inertia_kg_m2")]
                                   : LineOf(map.Take(given.back()));
    map.context().Fail(
        line, map.Key("fit") + ", " + map.Key("friction_file") + " or " + map.Key("friction") +
                  (given.empty() ? ": one of them is required" : ": give only one of them"));
  }
  if (given.front() == "friction") {
    p.friction = ReadFriction(map.PresentSection("friction"));
    return p;
  }
  const std::string key = given.front();
  const std::string value = map.String(key);
  const int line = map.context().line_of_key[map.Key(key)];
  if (key == "fit") {
    const std::string& dir = map.context().fit_dir;
    p.friction_file = (std::filesystem::path(dir) / value).string();
    if (!std::filesystem::exists(p.friction_file)) {
      FailMissingFit(map.context(), line, map.Key(key), value, p.friction_file,
                     "fit directory " + dir);
    }
  } else {
    p.friction_file = ResolveRelativeTo(map.context().file, value);
    if (!std::filesystem::exists(p.friction_file)) {
      FailMissingFit(map.context(), line, map.Key(key), value, p.friction_file,
                     "relative to " + map.context().file);
    }
  }
  p.friction = LoadFrictionFile(p.friction_file);
  return p;
}

// The friction is written as `friction_file:`, the fitted file it was read
// from, relative to `directory` (an inline friction has no file: not written).
std::string WriteModel(const CompensatorParams& params, const std::string& directory) {
  const ModelCompensatorParams& p = params.Get<ModelCompensator>();
  if (p.friction_file.empty()) {
    throw std::invalid_argument(
        "a model compensator with an inline friction: map cannot be written (no fitted file)");
  }
  const std::filesystem::path base =
      std::filesystem::absolute(directory.empty() ? "." : directory).lexically_normal();
  const std::string friction_file = std::filesystem::absolute(p.friction_file)
                                        .lexically_normal()
                                        .lexically_relative(base)
                                        .string();
  const char* observer = p.observer == FrictionObserverType::kLuGre ? "lugre" : "static";
  return WriteFeedback(p.feedback) + "inertia_kg_m2: " + YamlNumber(p.inertia_kg_m2) + "\n" +
         "observer: " + observer + "\n" +
         "observer_substeps: " + std::to_string(p.observer_substeps) + "\n" +
         "friction_file: " + friction_file + "  # the fit it was tuned with\n";
}

}  // namespace

CompensatorKind ModelKind() {
  return {ModelCompensator::kType,
          "fitted friction model: tau = kv*r + M_hat*theta_d_ddot + F_hat (LuGre or static "
          "observer on theta_d_dot)",
          true,
          "",
          [](StrictMap& map) { return CompensatorParams::Of<ModelCompensator>(ReadModel(map)); },
          WriteModel};
}

}  // namespace stiction::config
