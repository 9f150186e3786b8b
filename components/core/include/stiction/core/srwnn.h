#pragma once

#include <array>
#include <string>
#include <vector>

#include "stiction/core/compensator.h"

namespace stiction::core {

/// Signals the SRWNN can take as inputs (the paper: e, ė, θd, θ̇d, θ̈d).
enum class NetworkInput {
  kError,                // e [rad]
  kErrorRate,            // ė [rad/s]
  kFilteredError,        // r [rad/s]
  kDesiredPosition,      // θd [rad]
  kDesiredVelocity,      // θ̇d [rad/s]
  kDesiredAcceleration,  // θ̈d [rad/s²]
};
/// The name of each input in config files (`network.inputs`), one entry per
/// enumerator: NetworkInputName and the config reader both use this table.
struct NetworkInputNameEntry {
  const char* name{""};
  NetworkInput input{NetworkInput::kError};
};
inline constexpr std::array<NetworkInputNameEntry, 6> kNetworkInputNames = {{
    {"e", NetworkInput::kError},
    {"e_dot", NetworkInput::kErrorRate},
    {"r", NetworkInput::kFilteredError},
    {"theta_d", NetworkInput::kDesiredPosition},
    {"theta_d_dot", NetworkInput::kDesiredVelocity},
    {"theta_d_ddot", NetworkInput::kDesiredAcceleration},
}};
/// "e", "e_dot", "r", "theta_d", "theta_d_dot", "theta_d_ddot" (kNetworkInputNames).
const char* NetworkInputName(NetworkInput input);

/// Mexican-hat mother wavelet ψ(x) = (1 − x²)·exp(−x²/2).
double MexicanHat(double x);

/// How the raw signals v_i are brought onto the wavelets' support: x_i = v_i / s_i.
enum class InputScaling {
  kFixed,        // s_i = input_scale[i], constant (the paper's reproduction)
  kRunningPeak,  // s_i(k) = the signal's own running peak (SrwnnInputScale)
};
/// The name of each scaling in config files (`network.input_scaling`).
struct InputScalingNameEntry {
  const char* name{""};
  InputScaling scaling{InputScaling::kFixed};
};
inline constexpr std::array<InputScalingNameEntry, 2> kInputScalingNames = {{
    {"fixed", InputScaling::kFixed},
    {"running-peak", InputScaling::kRunningPeak},
}};

/// The canonical self-recurrent wavelet network (Yoo, Park, Choi): for input i
/// and product node j, wavelet node ij computes
///   u = x_i + θ_ij·φ_ij(k−1),  z = (u − m_ij)/d_ij,  φ_ij(k) = ψ(z);
/// product node j: Φ_j = Π_i φ_ij; output y = Σ_j w_j Φ_j (+ Σ_i a_i x_i).
/// The inputs x_i are the raw signals divided by a scale s_i (input_scaling:
/// the fixed input_scale[i], or the signal's running peak, see
/// SrwnnInputScale). Per-node arrays are row-major: index i·product_nodes + j.
struct SrwnnNetworkParams {
  std::vector<NetworkInput> inputs;
  InputScaling input_scaling{InputScaling::kFixed};
  std::vector<double> input_scale;  // kFixed: one per input, > 0, in the signal's unit
  // kRunningPeak: the smallest scale of each input, > 0, in the signal's unit
  // (the scale a signal that stays below it is divided by, and the scale at start).
  std::vector<double> input_scale_floor;
  double input_scale_memory_s{0.0};  // kRunningPeak: > 0, decay time of the held peak [s]
  int product_nodes{2};
  std::vector<double> translation;    // m_ij
  std::vector<double> dilation;       // d_ij > 0
  std::vector<double> self_feedback;  // θ_ij
  bool linear_terms{false};           // add Σ a_i x_i, a adapted like w
  void Validate(const std::string& prefix = "network") const;
  int input_count() const { return static_cast<int>(inputs.size()); }
};

/// Adaptation: Ŵ(k) = Ŵ(k−1) + λ·Φ(k−1)·r(k−1)·Ts — the discretised
/// dŴ/dt = λ v_p r on the previous cycle's data — followed, if `projection`
/// is on, by the projection of [w; a] onto the ball ‖·‖₂ ≤ weight_norm_bound
/// (so the weights stay bounded whatever r does). Optional extension: gradient
/// adaptation of m, d, θ with rate `wavelet_learning_rate`, d kept ≥ min_dilation.
struct SrwnnAdaptationParams {
  double learning_rate{1300.0};  // λ
  double initial_weight{0.0};    // every w_j (and a_i) at start
  bool projection{true};
  double weight_norm_bound{100.0};
  bool adapt_wavelets{false};
  double wavelet_learning_rate{0.0};
  double min_dilation{1e-3};
  void Validate(const std::string& prefix = "adaptation") const;
};

/// Robust term of the control law: β = −εN·sgn(r), or −εN·sat(r/φ) with a
/// boundary layer φ > 0 to avoid chattering.
struct RobustTermParams {
  double gain_nm{0.0};               // εN [N·m]
  double boundary_layer_rad_s{0.0};  // φ [rad/s]; 0 = pure sign
  void Validate(const std::string& prefix = "robust") const;
};

struct SrwnnParams {
  FeedbackParams feedback;
  SrwnnNetworkParams network;
  SrwnnAdaptationParams adaptation;
  RobustTermParams robust;
  void Validate(const std::string& prefix = "") const;
};

/// The scale s_i of each network input, x_i = v_i / s_i.
///
/// kFixed: s_i = input_scale[i]. kRunningPeak: a peak detector with slow decay,
///   s_i(k) = max(floor_i, |v_i(k)|, s_i(k−1)·exp(−Ts/T_mem)),  s_i(−1) = floor_i,
/// T_mem = input_scale_memory_s. By construction |x_i(k)| ≤ 1 on every cycle
/// and every trajectory (s_i ≥ |v_i(k)|), and
///   floor_i ≤ s_i(k) ≤ max(floor_i, max_{l≤k} |v_i(l)|),
/// so the scale stays bounded by the largest signal seen and never reaches
/// zero. It follows a larger motion at once and a smaller one within a few
/// T_mem. It is state (reset with the compensator) and a pure function of the
/// inputs seen, so a lane computes the same in process and over DDS.
class SrwnnInputScale {
 public:
  explicit SrwnnInputScale(const SrwnnNetworkParams& network);
  /// Updates the scales with this cycle's raw signals v (input_count()
  /// values, finite) and writes x_i = v_i / s_i into `scaled`.
  void Apply(const double* signals, double* scaled, double servo_period_s);
  /// s_i after the last Apply() (floor_i, or input_scale[i], after Reset()).
  const std::vector<double>& scales() const { return scales_; }
  void Reset();

 private:
  InputScaling scaling_{InputScaling::kFixed};
  std::vector<double> initial_;  // input_scale (kFixed) or input_scale_floor
  double memory_s_{0.0};
  std::vector<double> scales_;
};

/// The network alone: forward pass with self-recurrent memory, and the
/// adaptation laws. No allocation after construction.
class SrwnnNetwork {
 public:
  SrwnnNetwork(const SrwnnNetworkParams& network, const SrwnnAdaptationParams& adaptation);

  /// Forward pass on scaled inputs x (input_count() values); returns y and
  /// keeps φ(k), Φ(k) as the recurrent memory and the data for adaptation.
  double Forward(const double* x);

  /// w_j += λ·Ts·r·Φ_j (and a_i += λ·Ts·r·x_i) on the data of the last
  /// Forward(), then the projection. `filtered_error` is that cycle's r.
  void AdaptWeights(double filtered_error_rad_s, double servo_period_s);

  /// Gradient step on m, d, θ (the extension), same data as AdaptWeights.
  void AdaptWavelets(double filtered_error_rad_s, double servo_period_s);

  /// ‖[w; a]‖₂.
  double WeightNorm() const;
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<double>& linear_weights() const { return linear_weights_; }
  const std::vector<double>& wavelet_outputs() const { return phi_; }
  const std::vector<double>& product_outputs() const { return products_; }
  const SrwnnNetworkParams& params() const { return net_; }
  /// Overrides the weights (tests, warm starts). Throws ValidationError if
  /// the size is not product_nodes.
  void set_weights(const std::vector<double>& weights);
  void Reset();

 private:
  void Project();

  SrwnnNetworkParams net_;
  SrwnnNetworkParams initial_net_;
  SrwnnAdaptationParams adapt_;
  std::vector<double> weights_;         // w_j
  std::vector<double> linear_weights_;  // a_i (empty unless linear_terms)
  std::vector<double> phi_;             // φ_ij(k)
  std::vector<double> phi_previous_;    // φ_ij(k−1) used by the last Forward
  std::vector<double> z_;               // z_ij of the last Forward
  std::vector<double> x_;               // last inputs
  std::vector<double> products_;        // Φ_j(k)
};

/// The SRWNN compensator: τ = f̂ + kv·r − β, f̂ the network output,
/// β = −εN·sgn(r) (see RobustTermParams). The weight (and wavelet) laws run
/// only on cycles whose previous output the joint applied unclipped
/// (ControlInput::previous.adaptation_valid()); otherwise the weights are
/// frozen while the forward pass and the feedback go on.
///
/// Input scaling (SrwnnInputScale). The raw signals v = [e, ė, θd, …] reach
/// the wavelets as x_i = v_i / s_i. A fixed s_i (the paper's reproduction,
/// srwnn_paper.yaml) fits one trajectory: on a larger or faster one x_i leaves
/// the wavelets' support, Φ_j → 0 and the weight law stops learning. With
/// `running-peak` (srwnn.yaml, the default) s_i is the signal's own running
/// peak, so |x_i| ≤ 1 on any trajectory and, with m = 0, θ = 0, d = 5, every
/// Φ_j stays in [0.74, 1]: the adaptation gain λ·ΣΦ_j² is bounded above and
/// below whatever the amplitude or speed. The scales update on every cycle
/// (also when the weights are frozen: a larger scale only moves x toward the
/// wavelets' centre) and reset with the compensator.
class SrwnnCompensator final : public Compensator {
 public:
  explicit SrwnnCompensator(const SrwnnParams& params);
  ControlOutput Update(const ControlInput& input, double servo_period_s) override;
  void Reset() override;
  static constexpr const char* kType = "srwnn";
  using Params = SrwnnParams;
  static void ValidateParams(const Params& params, const std::string& prefix) {
    params.Validate(prefix);
  }
  const char* type() const override { return kType; }
  const SrwnnNetwork& network() const { return network_; }
  const SrwnnInputScale& input_scale() const { return input_scale_; }

 private:
  SrwnnParams params_;
  FilteredError error_;
  SrwnnNetwork network_;
  SrwnnInputScale input_scale_;
  std::vector<double> signals_;  // v_i, raw
  std::vector<double> x_;        // x_i = v_i / s_i
  bool has_previous_{false};
  double previous_filtered_error_{0.0};
};

}  // namespace stiction::core
