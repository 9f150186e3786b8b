#include <algorithm>

#include "stiction/core/config_readers.h"
#include "stiction/core/srwnn.h"

namespace stiction::core {

namespace {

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

}  // namespace

CompensatorKind SrwnnKind() {
  return {SrwnnCompensator::kType,
          "self-recurrent wavelet neural network: tau = f_hat + kv*r - beta, online weight law",
          true, "srwnn.yaml", [](StrictMap& map) {
            SrwnnParams p;
            p.feedback = ReadFeedback(map.Section("feedback"));
            p.network = ReadNetwork(map.Section("network"));
            p.adaptation = ReadAdaptation(map.Section("adaptation"));
            if (map.Has("robust")) p.robust = ReadRobust(map.PresentSection("robust"));
            return CompensatorParams::Of<SrwnnCompensator>(p);
          }};
}

}  // namespace stiction::core
