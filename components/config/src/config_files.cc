#include "stiction/config/config_files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "stiction/config/config_readers.h"
#include "stiction/core/errors.h"
#include "stiction/core/validate.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::ConfigError;
using core::DriftEvent;
using core::EncoderParams;
using core::FormatValue;
using core::FrictionModelType;
using core::FrictionParams;
using core::FrictionRipple;
using core::FrictionThermalParams;
using core::JointFrictionModelType;
using core::JointParams;
using core::kFrictionModelNames;
using core::kJointFrictionModelNames;
using core::kTrajectoryNames;
using core::LaneSpec;
using core::LoadParams;
using core::LoadStep;
using core::MaxwellSlipElement;
using core::MaxwellSlipParams;
using core::NegativeDirectionLevels;
using core::RippleHarmonic;
using core::ScenarioParams;
using core::SineComponent;
using core::TrajectoryParams;
using core::TrajectoryType;
using core::UnmodelledFrictionParams;
using core::ValidationError;
using core::VelocitySweepProfile;

namespace {

// The keys of `model` (already read into p.model); the caller finishes the map.
void ReadFrictionKeys(StrictMap& map, FrictionParams& p) {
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
}

// The simulated joint's friction beyond the model's keys
// (unmodelled_friction.h), all optional, from the joint's `friction:` map.
UnmodelledFrictionParams ReadUnmodelledFriction(StrictMap& map) {
  UnmodelledFrictionParams u;
  if (map.Has("negative_direction")) {
    StrictMap n = map.PresentSection("negative_direction");
    NegativeDirectionLevels levels;
    levels.coulomb_nm = n.Number("coulomb_nm");
    levels.static_nm = n.Number("static_nm");
    levels.stribeck_velocity_rad_s = n.Number("stribeck_velocity_rad_s");
    n.Finish();
    u.negative_direction = levels;
  }
  if (map.Has("ripple")) {
    StrictMap r = map.PresentSection("ripple");
    FrictionRipple ripple;
    const YAML::Node order_node = r.Required("mesh_order");
    const std::int64_t order = r.Integer("mesh_order", 0);
    if (order < 1 || order > 100000) {
      r.context().Fail(LineOf(order_node), r.Key("mesh_order") + " = " + std::to_string(order) +
                                               " must be in [1, 100000]");
    }
    ripple.mesh_order = static_cast<int>(order);
    const YAML::Node list = r.Required("harmonics");
    if (!list.IsSequence()) r.context().Fail(LineOf(list), r.Key("harmonics") + " must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      StrictMap item(list[i], r.context(), r.Key("harmonics[" + std::to_string(i) + "]"),
                     LineOf(list[i]));
      RippleHarmonic h;
      const std::int64_t k = item.Integer("order", 1);
      if (k < 1 || k > 1000) {
        item.context().Fail(
            item.context().line_of_key[item.Key("order")],
            item.Key("order") + " = " + std::to_string(k) + " must be in [1, 1000]");
      }
      h.order = static_cast<int>(k);
      h.amplitude = item.Number("amplitude");
      h.phase_rad = item.Number("phase_rad", 0.0);
      item.Finish();
      ripple.harmonics.push_back(h);
    }
    r.Finish();
    u.ripple = ripple;
  }
  if (map.Has("thermal")) {
    StrictMap t = map.PresentSection("thermal");
    FrictionThermalParams thermal;
    thermal.thermal_resistance_k_w = t.Number("thermal_resistance_k_w");
    thermal.time_constant_s = t.Number("time_constant_s");
    thermal.coulomb_per_k = t.Number("coulomb_per_k");
    thermal.viscous_per_k = t.Number("viscous_per_k");
    t.Finish();
    u.thermal = thermal;
  }
  return u;
}

}  // namespace

FrictionParams ReadFriction(StrictMap map) {
  FrictionParams p;
  p.model = map.Choice("model", kFrictionModelNames);
  ReadFrictionKeys(map, p);
  map.Finish();
  return p;
}

namespace {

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
  {
    StrictMap friction = map.Section("friction");
    // Joint files also take `model: gms` (unmodelled_friction.h).
    const JointFrictionModelType model = friction.Choice("model", kJointFrictionModelNames);
    switch (model) {
      case JointFrictionModelType::kLuGre:
        p.friction.model = FrictionModelType::kLuGre;
        break;
      case JointFrictionModelType::kStribeck:
      case JointFrictionModelType::kGms:
        p.friction.model = FrictionModelType::kStribeck;
        break;
      case JointFrictionModelType::kCoulombViscous:
        p.friction.model = FrictionModelType::kCoulombViscous;
        break;
    }
    ReadFrictionKeys(friction, p.friction);
    p.unmodelled_friction = ReadUnmodelledFriction(friction);
    if (model == JointFrictionModelType::kGms) {
      MaxwellSlipParams gms;
      const YAML::Node list = friction.Required("elements");
      if (!list.IsSequence()) {
        friction.context().Fail(LineOf(list), friction.Key("elements") + " must be a list");
      }
      for (std::size_t i = 0; i < list.size(); ++i) {
        StrictMap item(list[i], friction.context(),
                       friction.Key("elements[" + std::to_string(i) + "]"), LineOf(list[i]));
        MaxwellSlipElement e;
        e.stiffness_nm_rad = item.Number("stiffness_nm_rad");
        e.weight = item.Number("weight");
        item.Finish();
        gms.elements.push_back(e);
      }
      gms.element_damping_nm_s_rad = friction.Number("element_damping_nm_s_rad");
      gms.slip_attraction_nm_s = friction.Number("slip_attraction_nm_s");
      p.unmodelled_friction.gms = gms;
    }
    friction.Finish();
  }
  if (map.Has("encoder")) {
    p.encoder = ReadEncoder(map.PresentSection("encoder"));
  }
  map.Finish();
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

// A trajectory map. With `base` and no `type:` key it is a partial override
// (a lane's `trajectory: {phase_rad: 1.0}`): every key is optional, starts
// from `base`, and only the keys of base's type are accepted.
TrajectoryParams ReadTrajectory(StrictMap map, const TrajectoryParams* base = nullptr) {
  const bool partial = base != nullptr && !map.Has("type");
  TrajectoryParams p = partial ? *base : TrajectoryParams{};
  if (!partial) {
    p.type = map.Choice("type", kTrajectoryNames);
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

// Loads a file a scenario refers to; its errors also name the scenario and key.
template <typename Load>
auto LoadReferenced(const YamlFileContext& context, int line, const std::string& key, Load load) {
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
  return ReadYamlFile<JointParams>(path, "", ReadJoint);
}

FrictionParams LoadFrictionFile(const std::string& path) {
  return ReadYamlFile<FrictionParams>(path, "", ReadFrictionFileRoot, "friction");
}

namespace {

// `joint:` of a scenario or of a lane (`key`): a joint file relative to the
// scenario `path`, or an inline map.
JointParams ReadJointReference(YamlFileContext& context, const YAML::Node& joint,
                               const std::string& key, const std::string& path) {
  if (joint.IsScalar()) {
    return LoadReferenced(context, LineOf(joint), key,
                          [&] { return LoadJointFile(ResolveRelativeTo(path, joint.Scalar())); });
  }
  return ReadJoint(StrictMap(joint, context, key, LineOf(joint)));
}

}  // namespace

CompensatorParams LoadCompensatorFile(const std::string& path, const ConfigOptions& options) {
  return ReadYamlFile<CompensatorParams>(path, options.fit_dir, ReadCompensator);
}

ScenarioParams LoadScenarioFile(const std::string& path, const ConfigOptions& options,
                                std::vector<LeftOutLane>* left_out) {
  YamlFileContext context{path, {}, options.fit_dir};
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

}  // namespace stiction::config
