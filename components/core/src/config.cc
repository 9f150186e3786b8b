#include "stiction/core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "stiction/core/errors.h"
#include "stiction/core/input_file.h"
#include "stiction/core/validate.h"

namespace stiction::core {

namespace {

// Where each key of one file was found, so that a ValidationError raised later
// by Validate() can be turned into "FILE:LINE: ...".
struct FileContext {
  std::string file;
  std::map<std::string, int> line_of_key;
  std::string fit_dir;  // where `fit:` names are looked up

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw ConfigError(file + ":" + std::to_string(line) + ": " + message);
  }

  [[noreturn]] void Rethrow(const ValidationError& error) const {
    // Longest known prefix of the failing key gives the best line.
    std::string key = error.key();
    while (!key.empty()) {
      const auto it = line_of_key.find(key);
      if (it != line_of_key.end()) Fail(it->second, error.what());
      const std::size_t cut = key.find_last_of(".[");
      if (cut == std::string::npos) break;
      key.resize(cut);
    }
    throw ConfigError(file + ": " + error.what());
  }
};

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

std::string Quote(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "null";
}

// A YAML map read strictly: each key is taken at most once, and Finish()
// rejects any key nobody took.
class StrictMap {
 public:
  StrictMap(const YAML::Node& node, FileContext& context, std::string path, int line)
      : node_(node), context_(context), path_(std::move(path)) {
    if (!node_.IsMap()) {
      context_.Fail(line, (path_.empty() ? std::string("the file") : path_) +
                              " must be a map of keys, found " + Quote(node_));
    }
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      if (!seen.insert(key).second) {
        context_.Fail(LineOf(entry.first), "duplicate key " + Key(key));
      }
    }
  }

  std::string Key(const std::string& key) const { return JoinKey(path_, key); }

  bool Has(const std::string& key) const {
    const YAML::Node& node = node_;
    return static_cast<bool>(node[key]);
  }

  YAML::Node Take(const std::string& key) {
    taken_.insert(key);
    const YAML::Node& node = node_;
    YAML::Node child = node[key];
    if (child) context_.line_of_key[Key(key)] = LineOf(child);
    return child;
  }

  YAML::Node Required(const std::string& key) {
    YAML::Node child = Take(key);
    if (!child || child.IsNull()) {
      context_.Fail(LineOf(node_), "missing required key " + Key(key));
    }
    return child;
  }

  /// A nested map that must be present / that is present (check Has first).
  StrictMap Section(const std::string& key) {
    YAML::Node child = Required(key);
    return StrictMap(child, context_, Key(key), LineOf(child));
  }
  StrictMap PresentSection(const std::string& key) {
    YAML::Node child = Take(key);
    return StrictMap(child, context_, Key(key), LineOf(child));
  }

  double Number(const std::string& key) { return ToNumber(key, Required(key)); }
  double Number(const std::string& key, double fallback) {
    YAML::Node child = Take(key);
    return child ? ToNumber(key, child) : fallback;
  }

  std::int64_t Integer(const std::string& key, std::int64_t fallback) {
    YAML::Node child = Take(key);
    if (!child) return fallback;
    const double value = ToNumber(key, child);
    if (std::floor(value) != value || std::abs(value) > 9.0e15) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be an integer");
    }
    return static_cast<std::int64_t>(value);
  }

  bool Bool(const std::string& key, bool fallback) {
    YAML::Node child = Take(key);
    if (!child) return fallback;
    bool value = false;
    if (!child.IsScalar() || !YAML::convert<bool>::decode(child, value)) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be true or false");
    }
    return value;
  }

  std::string String(const std::string& key) { return ToString(key, Required(key)); }
  std::string String(const std::string& key, const std::string& fallback) {
    YAML::Node child = Take(key);
    return child ? ToString(key, child) : fallback;
  }

  std::vector<double> Numbers(const std::string& key) {
    YAML::Node child = Required(key);
    if (!child.IsSequence()) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a list of numbers");
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < child.size(); ++i) {
      values.push_back(ToNumber(key + "[" + std::to_string(i) + "]", child[i]));
    }
    return values;
  }

  /// A list of numbers, or a list of lists flattened row-major (for per-node
  /// arrays written as one row per input).
  std::vector<double> Matrix(const std::string& key) {
    YAML::Node child = Required(key);
    if (!child.IsSequence()) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a list of lists");
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < child.size(); ++i) {
      const YAML::Node row = child[i];
      const std::string row_key = key + "[" + std::to_string(i) + "]";
      if (!row.IsSequence()) {
        context_.Fail(LineOf(row), Key(row_key) + " = " + Quote(row) +
                                       " must be a list (one value per product node)");
      }
      for (std::size_t j = 0; j < row.size(); ++j) {
        values.push_back(ToNumber(row_key + "[" + std::to_string(j) + "]", row[j]));
      }
    }
    return values;
  }

  template <typename Enum>
  Enum Choice(const std::string& key, const std::vector<std::pair<const char*, Enum>>& options,
              const Enum* fallback = nullptr) {
    YAML::Node child = fallback ? Take(key) : Required(key);
    if (!child) return *fallback;
    const std::string value = ToString(key, child);
    std::string names;
    for (const auto& option : options) {
      if (value == option.first) return option.second;
      names += names.empty() ? option.first : std::string(", ") + option.first;
    }
    context_.Fail(LineOf(child), Key(key) + " = '" + value + "' must be one of: " + names);
  }

  void Finish() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      if (taken_.count(key) == 0) {
        context_.Fail(LineOf(entry.first), "unknown key " + Key(key));
      }
    }
  }

  FileContext& context() { return context_; }
  const std::string& path() const { return path_; }

 private:
  double ToNumber(const std::string& key, const YAML::Node& child) const {
    double value = 0.0;
    if (!child.IsScalar() || !YAML::convert<double>::decode(child, value)) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a number");
    }
    // A quoted "1.5" (tag "!") or an explicit !!str is a string in YAML:
    // refuse it rather than guess.
    const std::string& tag = child.Tag();
    if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int") {
      context_.Fail(LineOf(child),
                    Key(key) + " = " + Quote(child) + " must be a number, not a quoted string");
    }
    context_.line_of_key[Key(key)] = LineOf(child);
    return value;
  }

  std::string ToString(const std::string& key, const YAML::Node& child) const {
    if (!child.IsScalar()) {
      context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a string");
    }
    return child.Scalar();
  }

  YAML::Node node_;
  FileContext& context_;
  std::string path_;
  std::set<std::string> taken_;
};

YAML::Node LoadYaml(const std::string& path) {
  RequireRegularFileIfExists(path, "config");
  std::ifstream stream(path);
  if (!stream) {
    throw ConfigError("cannot open config file '" + path + "': " + std::strerror(errno));
  }
  std::stringstream buffer;
  buffer << stream.rdbuf();
  if (stream.bad()) {
    throw ConfigError("cannot read config file '" + path + "': " + std::strerror(errno));
  }
  try {
    YAML::Node root = YAML::Load(buffer.str());
    if (!root || root.IsNull()) throw ConfigError(path + ": the file is empty");
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

// ---- sections --------------------------------------------------------------

FrictionParams ReadFriction(StrictMap map) {
  FrictionParams p;
  p.model = map.Choice<FrictionModelType>(
      "model", {{"lugre", FrictionModelType::kLuGre},
                {"stribeck", FrictionModelType::kStribeck},
                {"coulomb-viscous", FrictionModelType::kCoulombViscous}});
  p.coulomb_nm = map.Number("coulomb_nm");
  p.sigma2_nm_s_rad = map.Number("sigma2_nm_s_rad");
  if (p.model == FrictionModelType::kCoulombViscous) {
    p.static_nm = p.coulomb_nm;
  } else {
    p.static_nm = map.Number("static_nm");
    p.stribeck_velocity_rad_s = map.Number("stribeck_velocity_rad_s");
  }
  if (p.model == FrictionModelType::kLuGre) {
    p.sigma0_nm_rad = map.Number("sigma0_nm_rad");
    p.sigma1_nm_s_rad = map.Number("sigma1_nm_s_rad");
  }
  map.Finish();
  return p;
}

EncoderParams ReadEncoder(StrictMap map) {
  EncoderParams p;
  p.counts_per_rev = map.Integer("counts_per_rev", 0);
  p.noise_std_rad = map.Number("noise_std_rad", 0.0);
  map.Finish();
  return p;
}

JointParams ReadJoint(StrictMap map) {
  JointParams p;
  p.inertia_kg_m2 = map.Number("inertia_kg_m2");
  p.viscous_nm_s_rad = map.Number("viscous_nm_s_rad", 0.0);
  p.stiffness_nm_rad = map.Number("stiffness_nm_rad", 0.0);
  p.gravity_nm = map.Number("gravity_nm", 0.0);
  p.torque_limit_nm = map.Number("torque_limit_nm");
  p.integration_substeps = static_cast<int>(map.Integer("integration_substeps", 10));
  p.friction = ReadFriction(map.Section("friction"));
  if (map.Has("encoder")) {
    p.encoder = ReadEncoder(map.PresentSection("encoder"));
  }
  map.Finish();
  return p;
}

FeedbackParams ReadFeedback(StrictMap map) {
  FeedbackParams p;
  p.lambda_per_s = map.Number("lambda_per_s");
  p.kv_nm_s_rad = map.Number("kv_nm_s_rad");
  p.error_rate_filter_hz = map.Number("error_rate_filter_hz", 0.0);
  map.Finish();
  return p;
}

// network.input_scaling and the scales of that kind: `input_scale` (fixed), or
// `input_scale_floor` and `input_scale_memory_s` (running-peak). A scale key of
// the other kind is an error at its line.
void ReadInputScaling(StrictMap& map, SrwnnNetworkParams& p) {
  std::vector<std::pair<const char*, InputScaling>> options;
  for (const InputScalingNameEntry& entry : kInputScalingNames) {
    options.emplace_back(entry.name, entry.scaling);
  }
  const InputScaling fixed = InputScaling::kFixed;
  p.input_scaling = map.Choice<InputScaling>("input_scaling", options, &fixed);
  const bool running_peak = p.input_scaling == InputScaling::kRunningPeak;
  for (const char* key : {"input_scale", "input_scale_floor", "input_scale_memory_s"}) {
    const bool belongs = (std::string(key) == "input_scale") != running_peak;
    if (!belongs && map.Has(key)) {
      map.context().Fail(LineOf(map.Take(key)),
                         map.Key(key) + " is for " + map.Key("input_scaling") + " = " +
                             (running_peak ? "fixed" : "running-peak") + " only (here it is " +
                             (running_peak ? "running-peak" : "fixed") + ")");
    }
  }
  if (running_peak) {
    p.input_scale_floor = map.Numbers("input_scale_floor");
    p.input_scale_memory_s = map.Number("input_scale_memory_s");
  } else {
    p.input_scale = map.Numbers("input_scale");
  }
}

SrwnnNetworkParams ReadNetwork(StrictMap map) {
  SrwnnNetworkParams p;
  const YAML::Node inputs = map.Required("inputs");
  if (!inputs.IsSequence()) {
    map.context().Fail(LineOf(inputs),
                       map.Key("inputs") + " = " + Quote(inputs) + " must be a list of signals");
  }
  std::string names;
  for (const NetworkInputNameEntry& entry : kNetworkInputNames) {
    names += names.empty() ? entry.name : std::string(", ") + entry.name;
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string value = inputs[i].IsScalar() ? inputs[i].Scalar() : "";
    const auto* entry =
        std::find_if(kNetworkInputNames.begin(), kNetworkInputNames.end(),
                     [&](const NetworkInputNameEntry& e) { return value == e.name; });
    if (entry == kNetworkInputNames.end()) {
      map.context().Fail(LineOf(inputs[i]), map.Key("inputs[" + std::to_string(i) + "]") + " = " +
                                                Quote(inputs[i]) + " must be one of: " + names);
    }
    p.inputs.push_back(entry->input);
  }
  ReadInputScaling(map, p);
  p.product_nodes = static_cast<int>(map.Integer("product_nodes", 2));
  p.translation = map.Matrix("translation");
  p.dilation = map.Matrix("dilation");
  p.self_feedback = map.Matrix("self_feedback");
  p.linear_terms = map.Bool("linear_terms", false);
  map.Finish();
  return p;
}

SrwnnAdaptationParams ReadAdaptation(StrictMap map) {
  SrwnnAdaptationParams p;
  p.learning_rate = map.Number("learning_rate");
  p.initial_weight = map.Number("initial_weight", 0.0);
  p.projection = map.Bool("projection", true);
  p.weight_norm_bound = map.Number("weight_norm_bound", p.weight_norm_bound);
  p.adapt_wavelets = map.Bool("adapt_wavelets", false);
  p.wavelet_learning_rate = map.Number("wavelet_learning_rate", 0.0);
  p.min_dilation = map.Number("min_dilation", p.min_dilation);
  map.Finish();
  return p;
}

RobustTermParams ReadRobust(StrictMap map) {
  RobustTermParams p;
  p.gain_nm = map.Number("gain_nm", 0.0);
  p.boundary_layer_rad_s = map.Number("boundary_layer_rad_s", 0.0);
  map.Finish();
  return p;
}

// type: srwnn: the sections after `feedback:` (network, adaptation, robust).
SrwnnParams ReadSrwnn(StrictMap& map, const FeedbackParams& feedback) {
  SrwnnParams p;
  p.feedback = feedback;
  p.network = ReadNetwork(map.Section("network"));
  p.adaptation = ReadAdaptation(map.Section("adaptation"));
  if (map.Has("robust")) p.robust = ReadRobust(map.PresentSection("robust"));
  return p;
}

// A friction file as `stiction fit` writes it: the model under `friction:` (the
// keys of a joint file's friction section) and a `fit:` map of metadata
// (standard errors, residuals, data files) that is consumed, not interpreted.
FrictionParams ReadFrictionFileRoot(StrictMap map) {
  FrictionParams p = ReadFriction(map.Section("friction"));
  if (map.Has("fit")) {
    const YAML::Node fit = map.Take("fit");
    if (!fit.IsMap()) map.context().Fail(LineOf(fit), "fit = " + Quote(fit) + " must be a map");
  }
  map.Finish();
  return p;
}

FrictionParams LoadFrictionWhole(const std::string& path) {
  FileContext context{path, {}, {}};
  const YAML::Node root = LoadYaml(path);
  FrictionParams p = ReadFrictionFileRoot(StrictMap(root, context, "", 1));
  try {
    p.Validate("friction");
  } catch (const ValidationError& e) {
    context.Rethrow(e);
  }
  return p;
}

// The fitted friction file `path`, named by `key` at `line`, which must exist.
[[noreturn]] void FailMissingFit(const FileContext& context, int line, const std::string& key,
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
ModelCompensatorParams ReadModel(StrictMap& map, const FeedbackParams& feedback) {
  ModelCompensatorParams p;
  p.feedback = feedback;
  p.inertia_kg_m2 = map.Number("inertia_kg_m2");
  p.observer = map.Choice<FrictionObserverType>(
      "observer",
      {{"lugre", FrictionObserverType::kLuGre}, {"static", FrictionObserverType::kStatic}});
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
  p.friction = LoadFrictionWhole(p.friction_file);
  return p;
}

CompensatorParams ReadCompensator(StrictMap map) {
  CompensatorParams p;
  p.type =
      map.Choice<CompensatorType>("type", {{"pd", CompensatorType::kPd},
                                           {"srwnn", CompensatorType::kSrwnn},
                                           {"model", CompensatorType::kModel},
                                           {"torque-profile", CompensatorType::kTorqueProfile}});
  if (p.type == CompensatorType::kTorqueProfile) {  // open loop: no feedback section
    StrictMap profile = map.Section("torque_profile");
    p.torque_profile.peak_torque_nm = profile.Number("peak_torque_nm");
    p.torque_profile.ramp_rate_nm_s = profile.Number("ramp_rate_nm_s");
    p.torque_profile.step_torque_nm = profile.Number("step_torque_nm");
    p.torque_profile.step_hold_s = profile.Number("step_hold_s");
    p.torque_profile.rest_s = profile.Number("rest_s");
    profile.Finish();
    map.Finish();
    return p;
  }
  const FeedbackParams feedback = ReadFeedback(map.Section("feedback"));
  p.feedback = feedback;
  if (p.type == CompensatorType::kSrwnn) p.srwnn = ReadSrwnn(map, feedback);
  if (p.type == CompensatorType::kModel) p.model = ReadModel(map, feedback);
  map.Finish();
  return p;
}

// A trajectory map. With `base` and no `type:` key it is a partial override
// (a lane's `trajectory: {phase_rad: 1.0}`): every key is optional, starts
// from `base`, and only the keys of base's type are accepted.
TrajectoryParams ReadTrajectory(StrictMap map, const TrajectoryParams* base = nullptr) {
  const bool partial = base != nullptr && !map.Has("type");
  TrajectoryParams p = partial ? *base : TrajectoryParams{};
  if (!partial) {
    p.type =
        map.Choice<TrajectoryType>("type", {{"sine", TrajectoryType::kSine},
                                            {"smooth-step", TrajectoryType::kSmoothStep},
                                            {"ramp", TrajectoryType::kRamp},
                                            {"multi-sine", TrajectoryType::kMultiSine},
                                            {"velocity-sweep", TrajectoryType::kVelocitySweep}});
  }
  // A key that is required in a full map, optional (base's value) in a partial one.
  const auto required = [&](const std::string& key, double& field) {
    field = partial ? map.Number(key, field) : map.Number(key);
  };
  const auto optional = [&](const std::string& key, double& field, double fallback) {
    field = map.Number(key, partial ? field : fallback);
  };
  optional("offset_rad", p.offset_rad, 0.0);
  switch (p.type) {
    case TrajectoryType::kSine:
      required("amplitude_rad", p.amplitude_rad);
      required("period_s", p.period_s);
      optional("phase_rad", p.phase_rad, 0.0);
      break;
    case TrajectoryType::kSmoothStep:
      required("height_rad", p.height_rad);
      optional("start_s", p.start_s, 0.0);
      required("rise_time_s", p.rise_time_s);
      break;
    case TrajectoryType::kRamp:
      required("velocity_rad_s", p.velocity_rad_s);
      optional("start_s", p.start_s, 0.0);
      optional("accel_time_s", p.accel_time_s, 0.0);
      break;
    case TrajectoryType::kVelocitySweep: {
      VelocitySweepProfile& w = p.sweep;
      required("min_speed_rad_s", w.min_speed_rad_s);
      required("max_speed_rad_s", w.max_speed_rad_s);
      // Validate() checks the range; a value that does not even fit the int
      // is refused here, with the value as written in the file.
      const std::int64_t per_decade =
          map.Integer("speeds_per_decade", partial ? w.speeds_per_decade : 6);
      if (per_decade < std::numeric_limits<int>::min() ||
          per_decade > std::numeric_limits<int>::max()) {
        map.context().Fail(map.context().line_of_key[map.Key("speeds_per_decade")],
                           map.Key("speeds_per_decade") + " = " + std::to_string(per_decade) +
                               " must be in [" +
                               std::to_string(VelocitySweepProfile::kMinSpeedsPerDecade) + ", " +
                               std::to_string(VelocitySweepProfile::kMaxSpeedsPerDecade) + "]");
      }
      w.speeds_per_decade = static_cast<int>(per_decade);
      w.both_directions = map.Bool("both_directions", partial ? w.both_directions : true);
      required("settle_distance_rad", w.settle_distance_rad);
      required("min_plateau_s", w.min_plateau_s);
      required("max_plateau_s", w.max_plateau_s);
      required("max_acceleration_rad_s2", w.max_acceleration_rad_s2);
      required("dwell_s", w.dwell_s);
      break;
    }
    case TrajectoryType::kMultiSine: {
      // A partial override replaces the whole list, if it gives one.
      if (partial && !map.Has("components")) break;
      const YAML::Node list = map.Required("components");
      if (!list.IsSequence()) {
        map.context().Fail(LineOf(list), map.Key("components") + " must be a list");
      }
      p.components.clear();
      for (std::size_t i = 0; i < list.size(); ++i) {
        StrictMap item(list[i], map.context(), map.Key("components[" + std::to_string(i) + "]"),
                       LineOf(list[i]));
        SineComponent c;
        c.amplitude_rad = item.Number("amplitude_rad");
        c.period_s = item.Number("period_s");
        c.phase_rad = item.Number("phase_rad", 0.0);
        item.Finish();
        p.components.push_back(c);
      }
      break;
    }
  }
  map.Finish();
  return p;
}

LoadParams ReadLoad(StrictMap map) {
  LoadParams p;
  p.constant_nm = map.Number("constant_nm", 0.0);
  p.brake_nm = map.Number("brake_nm", 0.0);
  p.brake_smoothing_rad_s = map.Number("brake_smoothing_rad_s", p.brake_smoothing_rad_s);
  if (map.Has("steps")) {
    const YAML::Node list = map.Take("steps");
    if (!list.IsSequence()) map.context().Fail(LineOf(list), map.Key("steps") + " must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      StrictMap item(list[i], map.context(), map.Key("steps[" + std::to_string(i) + "]"),
                     LineOf(list[i]));
      LoadStep s;
      s.at_s = item.Number("at_s");
      s.constant_nm = item.Number("constant_nm", 0.0);
      s.brake_nm = item.Number("brake_nm", 0.0);
      item.Finish();
      p.steps.push_back(s);
    }
  }
  map.Finish();
  return p;
}

DriftEvent ReadDrift(StrictMap map) {
  DriftEvent d;
  d.start_s = map.Number("start_s");
  d.ramp_s = map.Number("ramp_s", 0.0);
  d.coulomb_scale = map.Number("coulomb_scale", 1.0);
  d.static_scale = map.Number("static_scale", 1.0);
  d.sigma0_scale = map.Number("sigma0_scale", 1.0);
  d.sigma1_scale = map.Number("sigma1_scale", 1.0);
  d.sigma2_scale = map.Number("sigma2_scale", 1.0);
  d.stribeck_velocity_scale = map.Number("stribeck_velocity_scale", 1.0);
  map.Finish();
  return d;
}

template <typename T, typename Reader>
T LoadWhole(const std::string& path, const ConfigOptions& options, Reader reader,
            const std::string& prefix_for_validate, bool validate) {
  FileContext context{path, {}, options.fit_dir};
  const YAML::Node root = LoadYaml(path);
  T params = reader(StrictMap(root, context, "", 1));
  if (validate) {
    try {
      params.Validate(prefix_for_validate);
    } catch (const ValidationError& e) {
      context.Rethrow(e);
    }
  }
  return params;
}

// Loads a file a scenario refers to; its errors also name the scenario and key.
template <typename Load>
auto LoadReferenced(const FileContext& context, int line, const std::string& key, Load load) {
  const std::string where = context.file + ":" + std::to_string(line) + ": " + key + ": ";
  try {
    return load();
  } catch (const MissingFitError& e) {
    throw MissingFitError(where + e.what(), e.fit_file());
  } catch (const ConfigError& e) {
    throw ConfigError(where + e.what());
  }
}

}  // namespace

std::string FitDirectory(const std::string& given) {
  if (!given.empty()) return given;
  const char* environment = std::getenv(kFitDirEnvironmentVariable);
  if (environment != nullptr && *environment != '\0') return environment;
  return kDefaultFitDir;
}

std::string ResolveRelativeTo(const std::string& base_file, const std::string& relative) {
  if (!relative.empty() && relative.front() == '/') return relative;
  const std::size_t slash = base_file.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? std::string(".") : base_file.substr(0, slash);
  return dir + "/" + relative;
}

JointParams LoadJointFile(const std::string& path) {
  return LoadWhole<JointParams>(path, ConfigOptions{}, ReadJoint, "", true);
}

FrictionParams LoadFrictionFile(const std::string& path) { return LoadFrictionWhole(path); }

namespace {

// `joint:` of a scenario or of a lane (`key`): a joint file relative to the
// scenario `path`, or an inline map.
JointParams ReadJointReference(FileContext& context, const YAML::Node& joint,
                               const std::string& key, const std::string& path) {
  if (joint.IsScalar()) {
    return LoadReferenced(context, LineOf(joint), key,
                          [&] { return LoadJointFile(ResolveRelativeTo(path, joint.Scalar())); });
  }
  return ReadJoint(StrictMap(joint, context, key, LineOf(joint)));
}

}  // namespace

CompensatorParams LoadCompensatorFile(const std::string& path, const ConfigOptions& options) {
  return LoadWhole<CompensatorParams>(path, options, ReadCompensator, "", true);
}

ScenarioParams LoadScenarioFile(const std::string& path, const ConfigOptions& options,
                                std::vector<LeftOutLane>* left_out) {
  FileContext context{path, {}, options.fit_dir};
  const YAML::Node root = LoadYaml(path);
  StrictMap map(root, context, "", 1);
  ScenarioParams s;
  s.source_file = path;
  s.name = map.String("name");
  s.description = map.String("description", "");
  s.servo_period_s = map.Number("servo_period_s");
  s.duration_s = map.Number("duration_s");
  if (map.Has("steady_state_from_s")) {
    // NaN is the "not set" marker, so a NaN written in the file is refused here.
    s.steady_state_from_s = map.Number("steady_state_from_s");
    if (!std::isfinite(s.steady_state_from_s)) {
      context.Fail(
          context.line_of_key["steady_state_from_s"],
          "steady_state_from_s = " + FormatValue(s.steady_state_from_s) + " must be finite");
    }
  }
  const std::int64_t seed = map.Integer("seed", 1);
  if (seed < 0)
    context.Fail(context.line_of_key["seed"], "seed = " + std::to_string(seed) + " must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);

  s.joint = ReadJointReference(context, map.Required("joint"), "joint", path);
  std::optional<EncoderParams> encoder;
  if (map.Has("encoder")) {
    // The scenario's encoder replaces the joint file's (quantisation studies),
    // for every lane's joint.
    encoder = ReadEncoder(map.PresentSection("encoder"));
    try {
      encoder->Validate("encoder");
    } catch (const ValidationError& e) {
      context.Rethrow(e);
    }
    s.joint.encoder = *encoder;
  }
  if (map.Has("load")) s.load = ReadLoad(map.PresentSection("load"));
  if (map.Has("drift")) {
    const YAML::Node list = map.Take("drift");
    if (!list.IsSequence()) context.Fail(LineOf(list), "drift must be a list of events");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.drift.push_back(ReadDrift(
          StrictMap(list[i], context, "drift[" + std::to_string(i) + "]", LineOf(list[i]))));
    }
  }
  s.trajectory = ReadTrajectory(map.Section("trajectory"));

  const YAML::Node lanes = map.Required("lanes");
  if (!lanes.IsSequence()) context.Fail(LineOf(lanes), "lanes must be a list of lanes");
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const std::string key = "lanes[" + std::to_string(i) + "]";
    StrictMap lane_map(lanes[i], context, key, LineOf(lanes[i]));
    LaneSpec lane;
    lane.name = lane_map.String("name");
    if (lane_map.Has("joint")) {
      const YAML::Node joint = lane_map.Take("joint");
      if (joint.IsScalar()) lane.joint_file = ResolveRelativeTo(path, joint.Scalar());
      lane.joint = ReadJointReference(context, joint, key + ".joint", path);
      if (encoder) lane.joint.encoder = *encoder;
      lane.own_joint = true;
    }
    if (lane_map.Has("trajectory")) {
      lane.trajectory = ReadTrajectory(lane_map.PresentSection("trajectory"), &s.trajectory);
      lane.own_trajectory = true;
    }
    const YAML::Node compensator = lane_map.Required("compensator");
    try {
      if (compensator.IsScalar()) {
        lane.compensator_file = ResolveRelativeTo(path, compensator.Scalar());
        lane.compensator = LoadReferenced(context, LineOf(compensator), key + ".compensator", [&] {
          return LoadCompensatorFile(lane.compensator_file, options);
        });
      } else {
        lane.compensator = ReadCompensator(
            StrictMap(compensator, context, key + ".compensator", LineOf(compensator)));
      }
    } catch (const MissingFitError& e) {
      if (left_out == nullptr) throw;
      left_out->push_back({lane.name, e});
      continue;
    }
    lane_map.Finish();
    s.lanes.push_back(std::move(lane));
  }
  InheritScenarioJointAndTrajectory(s);
  map.Finish();
  if (s.lanes.empty() && left_out != nullptr && !left_out->empty()) throw left_out->front().error;
  try {
    s.Validate();
  } catch (const ValidationError& e) {
    context.Rethrow(e);
  }
  return s;
}

std::string RebasedScenarioYaml(const std::string& path, const std::string& joint_file,
                                std::uint64_t seed, const ConfigOptions& options) {
  LoadScenarioFile(path, options);  // every error is reported as for the file itself
  YAML::Node root = LoadYaml(path);
  const auto absolute = [](const std::string& file) {
    return std::filesystem::absolute(file).lexically_normal().string();
  };
  if (!joint_file.empty()) {
    root["joint"] = absolute(joint_file);
  } else if (root["joint"].IsScalar()) {
    root["joint"] = absolute(ResolveRelativeTo(path, root["joint"].Scalar()));
  }
  root["seed"] = seed;
  for (YAML::Node lane : root["lanes"]) {
    // A lane's own joint stays its own: `joint_file` replaces the scenario's.
    YAML::Node lane_joint = static_cast<const YAML::Node&>(lane)["joint"];
    if (lane_joint && lane_joint.IsScalar()) {
      lane["joint"] = absolute(ResolveRelativeTo(path, lane_joint.Scalar()));
    }
    YAML::Node compensator = lane["compensator"];
    if (compensator.IsScalar()) {
      lane["compensator"] = absolute(ResolveRelativeTo(path, compensator.Scalar()));
    } else if (compensator.IsMap() &&
               static_cast<const YAML::Node&>(compensator)["friction_file"]) {
      compensator["friction_file"] =
          absolute(ResolveRelativeTo(path, compensator["friction_file"].Scalar()));
    }
  }
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string("# Rebased from ") + absolute(path) + "\n" + out.c_str() + "\n";
}

}  // namespace stiction::core
