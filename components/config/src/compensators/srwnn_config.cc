#include <algorithm>

#include "stiction/config/config_readers.h"
#include "stiction/config/config_writers.h"
#include "stiction/core/srwnn.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::InputScaling;
using core::InputScalingNameEntry;
using core::kInputScalingNames;
using core::kNetworkInputNames;
using core::NetworkInput;
using core::NetworkInputNameEntry;
using core::RobustTermParams;
using core::SrwnnAdaptationParams;
using core::SrwnnCompensator;
using core::SrwnnNetworkParams;
using core::SrwnnParams;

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

// A per-node array (row-major, i·product_nodes + j) as one row per input.
std::string NodeRows(const std::vector<double>& values, int product_nodes) {
  std::string out = "[";
  const std::size_t columns = static_cast<std::size_t>(product_nodes);
  for (std::size_t row = 0; row * columns < values.size(); ++row) {
    out += (row == 0 ? "" : ", ") +
           YamlNumberList(std::vector<double>(values.begin() + row * columns,
                                              values.begin() + (row + 1) * columns));
  }
  return out + "]";
}

const char* Bool(bool value) { return value ? "true" : "false"; }

std::string WriteSrwnn(const CompensatorParams& params, const std::string&) {
  const SrwnnParams& p = params.Get<SrwnnCompensator>();
  const SrwnnNetworkParams& n = p.network;
  std::string inputs;
  for (NetworkInput input : n.inputs) {
    inputs += (inputs.empty() ? "" : ", ") + std::string(NetworkInputName(input));
  }
  std::string out = WriteFeedback(p.feedback) + "network:\n  inputs: [" + inputs + "]\n";
  for (const InputScalingNameEntry& entry : kInputScalingNames) {
    if (entry.scaling == n.input_scaling) {
      out += "  input_scaling: " + std::string(entry.name) + "\n";
    }
  }
  if (n.input_scaling == InputScaling::kRunningPeak) {
    out += "  input_scale_floor: " + YamlNumberList(n.input_scale_floor) + "\n" +
           "  input_scale_memory_s: " + YamlNumber(n.input_scale_memory_s) + "\n";
  } else {
    out += "  input_scale: " + YamlNumberList(n.input_scale) + "\n";
  }
  const SrwnnAdaptationParams& a = p.adaptation;
  out += "  product_nodes: " + std::to_string(n.product_nodes) + "\n" +
         "  translation: " + NodeRows(n.translation, n.product_nodes) + "\n" +
         "  dilation: " + NodeRows(n.dilation, n.product_nodes) + "\n" +
         "  self_feedback: " + NodeRows(n.self_feedback, n.product_nodes) + "\n" +
         "  linear_terms: " + Bool(n.linear_terms) + "\n" + "adaptation:\n" +
         "  learning_rate: " + YamlNumber(a.learning_rate) + "\n" +
         "  initial_weight: " + YamlNumber(a.initial_weight) + "\n" +
         "  projection: " + Bool(a.projection) + "\n" +
         "  weight_norm_bound: " + YamlNumber(a.weight_norm_bound) + "\n" +
         "  adapt_wavelets: " + Bool(a.adapt_wavelets) + "\n" +
         "  wavelet_learning_rate: " + YamlNumber(a.wavelet_learning_rate) + "\n" +
         "  min_dilation: " + YamlNumber(a.min_dilation) + "\n" + "robust:\n" +
         "  gain_nm: " + YamlNumber(p.robust.gain_nm) + "\n" +
         "  boundary_layer_rad_s: " + YamlNumber(p.robust.boundary_layer_rad_s) + "\n";
  return out;
}

}  // namespace

CompensatorKind SrwnnKind() {
  return {SrwnnCompensator::kType,
          "self-recurrent wavelet neural network: tau = f_hat + kv*r - beta, online weight law",
          true,
          "srwnn.yaml",
          [](StrictMap& map) {
            SrwnnParams p;
            p.feedback = ReadFeedback(map.Section("feedback"));
            p.network = ReadNetwork(map.Section("network"));
            p.adaptation = ReadAdaptation(map.Section("adaptation"));
            if (map.Has("robust")) p.robust = ReadRobust(map.PresentSection("robust"));
            return CompensatorParams::Of<SrwnnCompensator>(p);
          },
          WriteSrwnn};
}

}  // namespace stiction::config
