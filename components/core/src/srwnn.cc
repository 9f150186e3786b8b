#include "stiction/core/srwnn.h"

#include <algorithm>
#include <cmath>

#include "stiction/core/friction_equations.h"
#include "stiction/core/validate.h"

namespace stiction::core {

const char* NetworkInputName(NetworkInput input) {
  for (const NetworkInputNameEntry& entry : kNetworkInputNames) {
    if (entry.input == input) return entry.name;
  }
  return "unknown";
}

double MexicanHat(double x) {
  const double x2 = x * x;
  return (1.0 - x2) * std::exp(-0.5 * x2);
}

namespace {
// dψ/dx = x·(x² − 3)·exp(−x²/2).
double MexicanHatSlope(double x) {
  const double x2 = x * x;
  return x * (x2 - 3.0) * std::exp(-0.5 * x2);
}

void RequireSize(const std::string& key, std::size_t size, std::size_t expected,
                 const std::string& why) {
  if (size != expected) {
    throw ValidationError(key, key + " has " + std::to_string(size) + " values, must have " +
                                   std::to_string(expected) + " (" + why + ")");
  }
}

// input_scaling and the scales it needs.
void ValidateInputScaling(const SrwnnNetworkParams& p, const std::string& prefix) {
  const std::size_t ni = p.inputs.size();
  // The scale of the other kind must be absent: a file that gives both would
  // leave its reader guessing which one the network uses.
  const auto require_absent = [&](const std::string& key, bool given, const char* scaling) {
    if (given) {
      throw ValidationError(JoinKey(prefix, key), JoinKey(prefix, key) + " is for " +
                                                      JoinKey(prefix, "input_scaling") + " = " +
                                                      scaling + " only");
    }
  };
  const auto require_scales = [&](const std::string& key, const std::vector<double>& scales) {
    RequireSize(JoinKey(prefix, key), scales.size(), ni, "one per input");
    for (std::size_t i = 0; i < ni; ++i) {
      RequirePositive(JoinKey(prefix, key + "[" + std::to_string(i) + "]"), scales[i]);
    }
  };
  switch (p.input_scaling) {
    case InputScaling::kFixed:
      require_scales("input_scale", p.input_scale);
      require_absent("input_scale_floor", !p.input_scale_floor.empty(), "running-peak");
      require_absent("input_scale_memory_s", p.input_scale_memory_s != 0.0, "running-peak");
      break;
    case InputScaling::kRunningPeak:
      require_scales("input_scale_floor", p.input_scale_floor);
      RequirePositive(JoinKey(prefix, "input_scale_memory_s"), p.input_scale_memory_s);
      require_absent("input_scale", !p.input_scale.empty(), "fixed");
      break;
  }
}
}  // namespace

void SrwnnNetworkParams::Validate(const std::string& prefix) const {
  if (inputs.empty()) {
    throw ValidationError(JoinKey(prefix, "inputs"),
                          JoinKey(prefix, "inputs") + " must list at least one input");
  }
  if (product_nodes < 1 || product_nodes > 64) {
    throw ValidationError(JoinKey(prefix, "product_nodes"),
                          JoinKey(prefix, "product_nodes") + " = " + std::to_string(product_nodes) +
                              " must be in [1, 64]");
  }
  const std::size_t ni = inputs.size();
  const std::size_t nodes = ni * static_cast<std::size_t>(product_nodes);
  ValidateInputScaling(*this, prefix);
  const std::string per_node =
      "inputs × product_nodes = " + std::to_string(ni) + " × " + std::to_string(product_nodes);
  RequireSize(JoinKey(prefix, "translation"), translation.size(), nodes, per_node);
  RequireSize(JoinKey(prefix, "dilation"), dilation.size(), nodes, per_node);
  RequireSize(JoinKey(prefix, "self_feedback"), self_feedback.size(), nodes, per_node);
  for (std::size_t k = 0; k < nodes; ++k) {
    const std::string at =
        "[" + std::to_string(k / product_nodes) + "][" + std::to_string(k % product_nodes) + "]";
    RequireFinite(JoinKey(prefix, "translation" + at), translation[k]);
    RequirePositive(JoinKey(prefix, "dilation" + at), dilation[k]);
    RequireFinite(JoinKey(prefix, "self_feedback" + at), self_feedback[k]);
  }
}

void SrwnnAdaptationParams::Validate(const std::string& prefix) const {
  RequireNonNegative(JoinKey(prefix, "learning_rate"), learning_rate);
  RequireFinite(JoinKey(prefix, "initial_weight"), initial_weight);
  RequirePositive(JoinKey(prefix, "weight_norm_bound"), weight_norm_bound);
  RequireNonNegative(JoinKey(prefix, "wavelet_learning_rate"), wavelet_learning_rate);
  RequirePositive(JoinKey(prefix, "min_dilation"), min_dilation);
}

void RobustTermParams::Validate(const std::string& prefix) const {
  RequireNonNegative(JoinKey(prefix, "gain_nm"), gain_nm);
  RequireNonNegative(JoinKey(prefix, "boundary_layer_rad_s"), boundary_layer_rad_s);
}

void SrwnnParams::Validate(const std::string& prefix) const {
  feedback.Validate(JoinKey(prefix, "feedback"));
  network.Validate(JoinKey(prefix, "network"));
  adaptation.Validate(JoinKey(prefix, "adaptation"));
  robust.Validate(JoinKey(prefix, "robust"));
}

SrwnnInputScale::SrwnnInputScale(const SrwnnNetworkParams& network)
    : scaling_(network.input_scaling),
      initial_(network.input_scaling == InputScaling::kFixed ? network.input_scale
                                                             : network.input_scale_floor),
      memory_s_(network.input_scale_memory_s),
      scales_(initial_) {
  network.Validate();
}

void SrwnnInputScale::Apply(const double* signals, double* scaled, double servo_period_s) {
  if (scaling_ == InputScaling::kRunningPeak) {
    const double decay = std::exp(-servo_period_s / memory_s_);
    for (std::size_t i = 0; i < scales_.size(); ++i) {
      scales_[i] = std::max({initial_[i], std::abs(signals[i]), decay * scales_[i]});
    }
  }
  for (std::size_t i = 0; i < scales_.size(); ++i) scaled[i] = signals[i] / scales_[i];
}

void SrwnnInputScale::Reset() { scales_ = initial_; }

SrwnnNetwork::SrwnnNetwork(const SrwnnNetworkParams& network,
                           const SrwnnAdaptationParams& adaptation)
    : net_(network), initial_net_(network), adapt_(adaptation) {
  net_.Validate();
  adapt_.Validate();
  const std::size_t nodes = net_.inputs.size() * static_cast<std::size_t>(net_.product_nodes);
  weights_.assign(static_cast<std::size_t>(net_.product_nodes), 0.0);
  linear_weights_.assign(net_.linear_terms ? net_.inputs.size() : 0, 0.0);
  phi_.assign(nodes, 0.0);
  phi_previous_.assign(nodes, 0.0);
  z_.assign(nodes, 0.0);
  x_.assign(net_.inputs.size(), 0.0);
  products_.assign(static_cast<std::size_t>(net_.product_nodes), 0.0);
  Reset();
}

void SrwnnNetwork::Reset() {
  net_ = initial_net_;
  std::fill(weights_.begin(), weights_.end(), adapt_.initial_weight);
  std::fill(linear_weights_.begin(), linear_weights_.end(), adapt_.initial_weight);
  std::fill(phi_.begin(), phi_.end(), 0.0);
  std::fill(phi_previous_.begin(), phi_previous_.end(), 0.0);
  std::fill(z_.begin(), z_.end(), 0.0);
  std::fill(x_.begin(), x_.end(), 0.0);
  std::fill(products_.begin(), products_.end(), 0.0);
}

void SrwnnNetwork::set_weights(const std::vector<double>& weights) {
  if (weights.size() != weights_.size()) {
    throw ValidationError("weights", "weights has " + std::to_string(weights.size()) +
                                         " values; the network has " +
                                         std::to_string(weights_.size()) + " product nodes");
  }
  weights_ = weights;
}

double SrwnnNetwork::Forward(const double* x) {
  const std::size_t ni = net_.inputs.size();
  const std::size_t np = static_cast<std::size_t>(net_.product_nodes);
  std::fill(products_.begin(), products_.end(), 1.0);
  for (std::size_t i = 0; i < ni; ++i) {
    x_[i] = x[i];
    for (std::size_t j = 0; j < np; ++j) {
      const std::size_t k = i * np + j;
      phi_previous_[k] = phi_[k];
      const double u = x[i] + net_.self_feedback[k] * phi_previous_[k];
      z_[k] = (u - net_.translation[k]) / net_.dilation[k];
      phi_[k] = MexicanHat(z_[k]);
      products_[j] *= phi_[k];
    }
  }
  double y = 0.0;
  for (std::size_t j = 0; j < np; ++j) y += weights_[j] * products_[j];
  for (std::size_t i = 0; i < linear_weights_.size(); ++i) y += linear_weights_[i] * x_[i];
  return y;
}

void SrwnnNetwork::AdaptWeights(double filtered_error_rad_s, double servo_period_s) {
  const double gain = adapt_.learning_rate * servo_period_s * filtered_error_rad_s;
  for (std::size_t j = 0; j < weights_.size(); ++j) weights_[j] += gain * products_[j];
  for (std::size_t i = 0; i < linear_weights_.size(); ++i) linear_weights_[i] += gain * x_[i];
  if (adapt_.projection) Project();
}

void SrwnnNetwork::AdaptWavelets(double filtered_error_rad_s, double servo_period_s) {
  if (!adapt_.adapt_wavelets || adapt_.wavelet_learning_rate == 0.0) return;
  const std::size_t ni = net_.inputs.size();
  const std::size_t np = static_cast<std::size_t>(net_.product_nodes);
  const double gain = adapt_.wavelet_learning_rate * servo_period_s * filtered_error_rad_s;
  for (std::size_t j = 0; j < np; ++j) {
    for (std::size_t i = 0; i < ni; ++i) {
      const std::size_t k = i * np + j;
      // ∂y/∂φ_ij = w_j Π_{l≠i} φ_lj (the product without node ij).
      double others = weights_[j];
      for (std::size_t l = 0; l < ni; ++l) {
        if (l != i) others *= phi_[l * np + j];
      }
      const double slope = MexicanHatSlope(z_[k]) * others / net_.dilation[k];
      // Truncated gradient: φ(k−1) is treated as a given input.
      net_.translation[k] += gain * (-slope);
      net_.self_feedback[k] += gain * slope * phi_previous_[k];
      net_.dilation[k] = std::max(adapt_.min_dilation, net_.dilation[k] + gain * (-slope * z_[k]));
    }
  }
}

double SrwnnNetwork::WeightNorm() const {
  double sum = 0.0;
  for (double w : weights_) sum += w * w;
  for (double a : linear_weights_) sum += a * a;
  return std::sqrt(sum);
}

void SrwnnNetwork::Project() {
  const double norm = WeightNorm();
  if (norm <= adapt_.weight_norm_bound) return;
  const double scale = adapt_.weight_norm_bound / norm;
  for (double& w : weights_) w *= scale;
  for (double& a : linear_weights_) a *= scale;
}

SrwnnCompensator::SrwnnCompensator(const SrwnnParams& params)
    : params_(params),
      error_(params.feedback),
      network_(params.network, params.adaptation),
      input_scale_(params.network),
      signals_(params.network.inputs.size(), 0.0),
      x_(params.network.inputs.size(), 0.0) {
  params_.Validate();
}

ControlOutput SrwnnCompensator::Update(const ControlInput& input, double servo_period_s) {
  ControlOutput out;
  if (RejectIfNotFinite(input, out)) return out;
  error_.Update(input, servo_period_s);
  const double r = error_.filtered_error_rad_s();

  // The weight law runs on the previous cycle's data (Φ(k−1), r(k−1)), and
  // only if the output of that cycle reached the joint unclipped: this
  // state's flags say what happened to it.
  if (has_previous_ && input.previous.adaptation_valid()) {
    network_.AdaptWeights(previous_filtered_error_, servo_period_s);
    network_.AdaptWavelets(previous_filtered_error_, servo_period_s);
  }

  const SrwnnNetworkParams& net = params_.network;
  for (std::size_t i = 0; i < net.inputs.size(); ++i) {
    double signal = 0.0;
    switch (net.inputs[i]) {
      case NetworkInput::kError:
        signal = error_.error_rad();
        break;
      case NetworkInput::kErrorRate:
        signal = error_.error_rate_rad_s();
        break;
      case NetworkInput::kFilteredError:
        signal = r;
        break;
      case NetworkInput::kDesiredPosition:
        signal = input.desired.position_rad;
        break;
      case NetworkInput::kDesiredVelocity:
        signal = input.desired.velocity_rad_s;
        break;
      case NetworkInput::kDesiredAcceleration:
        signal = input.desired.acceleration_rad_s2;
        break;
    }
    signals_[i] = signal;
  }
  input_scale_.Apply(signals_.data(), x_.data(), servo_period_s);
  const double friction_estimate = network_.Forward(x_.data());

  double robust = 0.0;
  const RobustTermParams& rb = params_.robust;
  if (rb.gain_nm > 0.0) {
    robust = rb.boundary_layer_rad_s > 0.0
                 ? rb.gain_nm * std::clamp(r / rb.boundary_layer_rad_s, -1.0, 1.0)
                 : rb.gain_nm * Sign(r);
  }

  out.tracking_error_rad = error_.error_rad();
  out.filtered_error_rad_s = r;
  out.friction_estimate_nm = friction_estimate;
  out.torque_nm = friction_estimate + error_.FeedbackTorque(input) + robust;
  out.weight_norm = network_.WeightNorm();
  has_previous_ = true;
  previous_filtered_error_ = r;
  last_output_ = out;
  return out;
}

void SrwnnCompensator::Reset() {
  error_.Reset();
  network_.Reset();
  input_scale_.Reset();
  has_previous_ = false;
  previous_filtered_error_ = 0.0;
  last_output_ = ControlOutput{};
  rejected_inputs_ = 0;
}

}  // namespace stiction::core
