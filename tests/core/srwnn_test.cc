#include "stiction/core/srwnn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stiction/config/config_files.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/errors.h"

namespace stiction::core {
namespace {

// The 2-input, 2-node network of the hand calculation below.
SrwnnNetworkParams HandNetwork() {
  SrwnnNetworkParams p;
  p.inputs = {NetworkInput::kError, NetworkInput::kDesiredVelocity};
  p.input_scale = {1.0, 1.0};
  p.product_nodes = 2;
  p.translation = {0.1, -0.2, 0.0, 0.5};    // m_ij, row i = input, column j = node
  p.dilation = {1.0, 2.0, 0.5, 1.0};        // d_ij
  p.self_feedback = {0.3, 0.0, 0.0, -0.4};  // θ_ij
  return p;
}

TEST(MexicanHat, MatchesDefinition) {
  EXPECT_DOUBLE_EQ(MexicanHat(0.0), 1.0);
  EXPECT_DOUBLE_EQ(MexicanHat(1.0), 0.0);
  EXPECT_NEAR(MexicanHat(2.0), -3.0 * std::exp(-2.0), 1e-15);
  EXPECT_DOUBLE_EQ(MexicanHat(-0.7), MexicanHat(0.7));
}

// Hand calculation, x = [0.5, −1], w = [2, −1], φ(−1) = 0:
//   φ00 = ψ((0.5 − 0.1)/1)   = 0.84·e^−0.08      = 0.775417730964774
//   φ01 = ψ((0.5 + 0.2)/2)   = 0.8775·e^−0.06125 = 0.825366025602210
//   φ10 = ψ((−1 − 0)/0.5)    = −3·e^−2           = −0.406005849709838
//   φ11 = ψ((−1 − 0.5)/1)    = −1.25·e^−1.125    = −0.405815584197937
//   Φ0 = φ00·φ10 = −0.314824134740428,  Φ1 = φ01·φ11 = −0.334946395856891
//   y = 2·Φ0 − Φ1 = −0.294701873623965
TEST(SrwnnNetwork, ForwardPassMatchesHandComputedExample) {
  SrwnnAdaptationParams adaptation;
  SrwnnNetwork net(HandNetwork(), adaptation);
  net.set_weights({2.0, -1.0});
  const double x[] = {0.5, -1.0};
  const double y = net.Forward(x);
  EXPECT_NEAR(net.wavelet_outputs()[0], 0.775417730964774, 1e-14);
  EXPECT_NEAR(net.wavelet_outputs()[1], 0.825366025602210, 1e-14);
  EXPECT_NEAR(net.wavelet_outputs()[2], -0.406005849709838, 1e-14);
  EXPECT_NEAR(net.wavelet_outputs()[3], -0.405815584197937, 1e-14);
  EXPECT_NEAR(net.product_outputs()[0], -0.314824134740428, 1e-14);
  EXPECT_NEAR(net.product_outputs()[1], -0.334946395856891, 1e-14);
  EXPECT_NEAR(y, -0.294701873623965, 1e-14);
}

// Second step with the same input: only the nodes with θ ≠ 0 change, and they
// see their own previous output:
//   φ00 = ψ((0.5 + 0.3·0.775417730964774 − 0.1)/1)           = 0.491009856931022
//   φ11 = ψ((−1 − 0.4·(−0.405815584197937) − 0.5)/1)          = −0.322644470473689
//   y = 2·(0.491009856931022·φ10) − (φ01·φ11)                 = −0.132405964080972
TEST(SrwnnNetwork, SelfRecurrenceUsesPreviousStepOutputs) {
  SrwnnNetwork net(HandNetwork(), SrwnnAdaptationParams{});
  net.set_weights({2.0, -1.0});
  const double x[] = {0.5, -1.0};
  net.Forward(x);
  const double y = net.Forward(x);
  EXPECT_NEAR(net.wavelet_outputs()[0], 0.491009856931022, 1e-14);
  EXPECT_NEAR(net.wavelet_outputs()[1], 0.825366025602210, 1e-14);  // θ01 = 0: unchanged
  EXPECT_NEAR(net.wavelet_outputs()[3], -0.322644470473689, 1e-14);
  EXPECT_NEAR(y, -0.132405964080972, 1e-14);
  // After Reset the memory is gone: the first-step values come back.
  net.Reset();
  net.set_weights({2.0, -1.0});
  EXPECT_NEAR(net.Forward(x), -0.294701873623965, 1e-14);
}

TEST(SrwnnNetwork, WeightLawMovesOutputInDirectionOfFilteredError) {
  SrwnnAdaptationParams adaptation;
  adaptation.learning_rate = 1300.0;
  SrwnnNetwork net(HandNetwork(), adaptation);
  const double x[] = {0.5, -1.0};
  const double y0 = net.Forward(x);
  EXPECT_DOUBLE_EQ(y0, 0.0);  // weights start at zero
  // r > 0: the joint lags, more torque is needed; the law must raise f̂.
  const double r = 0.01;
  const double ts = 1e-3;
  net.AdaptWeights(r, ts);
  // ΔW_j = λ·Ts·r·Φ_j exactly.
  EXPECT_NEAR(net.weights()[0], 1300.0 * ts * r * -0.314824134740428, 1e-15);
  EXPECT_NEAR(net.weights()[1], 1300.0 * ts * r * -0.334946395856891, 1e-15);
  net.Reset();
  net.Forward(x);
  net.AdaptWeights(r, ts);
  net.Reset();  // clears weights too; re-run without reset to compare outputs
  SrwnnNetwork fresh(HandNetwork(), adaptation);
  fresh.Forward(x);
  fresh.AdaptWeights(r, ts);
  const double y_up = fresh.Forward(x);
  // Δf̂ = λ·Ts·r·ΣΦ_j² > 0 for the same regressor (θ = 0 nodes; the recurrent
  // nodes moved slightly, so compare against the regressor of this call).
  double expected = 0.0;
  for (std::size_t j = 0; j < 2; ++j) expected += fresh.weights()[j] * fresh.product_outputs()[j];
  EXPECT_DOUBLE_EQ(y_up, expected);
  EXPECT_GT(y_up, 0.0);
  SrwnnNetwork down(HandNetwork(), adaptation);
  down.Forward(x);
  down.AdaptWeights(-r, ts);
  EXPECT_LT(down.Forward(x), 0.0);
}

TEST(SrwnnNetwork, ProjectionKeepsWeightsWithinBound) {
  SrwnnAdaptationParams adaptation;
  adaptation.learning_rate = 1e6;
  adaptation.projection = true;
  adaptation.weight_norm_bound = 3.0;
  SrwnnNetwork net(HandNetwork(), adaptation);
  const double x[] = {0.5, -1.0};
  double largest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    net.Forward(x);
    net.AdaptWeights(1.0, 1e-3);
    largest = std::max(largest, net.WeightNorm());
  }
  EXPECT_LE(largest, 3.0 + 1e-12);
  EXPECT_NEAR(net.WeightNorm(), 3.0, 1e-9);  // pushed to the bound and held there

  adaptation.projection = false;
  SrwnnNetwork unbounded(HandNetwork(), adaptation);
  for (int k = 0; k < 1000; ++k) {
    unbounded.Forward(x);
    unbounded.AdaptWeights(1.0, 1e-3);
  }
  EXPECT_GT(unbounded.WeightNorm(), 100.0);  // the bound is what held them
}

SrwnnParams PaperParams() {
  const CompensatorParams p = config::LoadCompensatorFile(std::string(STICTION_CONFIG_DIR) +
                                                          "/compensators/srwnn_paper.yaml");
  EXPECT_EQ(p.type, "srwnn");
  return p.Get<SrwnnCompensator>();
}

TEST(SrwnnCompensator, PaperConfigurationIsThePapers) {
  const SrwnnParams p = PaperParams();
  EXPECT_EQ(p.feedback.lambda_per_s, 5.0);
  EXPECT_EQ(p.feedback.kv_nm_s_rad, 40.0);
  EXPECT_EQ(p.adaptation.learning_rate, 1300.0);
  EXPECT_EQ(p.adaptation.initial_weight, 0.0);
  EXPECT_EQ(p.network.product_nodes, 2);
  EXPECT_EQ(p.network.inputs.size(), 5u);
  EXPECT_FALSE(p.adaptation.adapt_wavelets);
}

TEST(SrwnnCompensator, NonFiniteInputNeverReachesTheWeights) {
  SrwnnCompensator compensator(PaperParams());
  const double ts = 1e-3;
  ControlInput in;
  for (int k = 0; k < 50; ++k) {
    in.desired.position_rad = 1e-3 * k;
    in.desired.velocity_rad_s = 1.0;
    in.measured_position_rad = 0.0;
    compensator.Update(in, ts);
  }
  const std::vector<double> before = compensator.network().weights();
  const ControlOutput held = compensator.Update(in, ts);
  const std::vector<double> after_good = compensator.network().weights();
  ASSERT_NE(before, after_good);  // a good sample does adapt

  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  int rejected = 0;
  for (double bad : bad_values) {
    ControlInput corrupt = in;
    corrupt.measured_position_rad = bad;
    const ControlOutput out = compensator.Update(corrupt, ts);
    ++rejected;
    EXPECT_TRUE(out.input_rejected);
    EXPECT_DOUBLE_EQ(out.torque_nm, held.torque_nm);  // previous torque held
    EXPECT_EQ(compensator.network().weights(), after_good);
    corrupt = in;
    corrupt.desired.acceleration_rad_s2 = bad;
    EXPECT_TRUE(compensator.Update(corrupt, ts).input_rejected);
    ++rejected;
    EXPECT_EQ(compensator.network().weights(), after_good);
  }
  EXPECT_EQ(compensator.rejected_inputs(), static_cast<std::uint64_t>(rejected));
  // The loop carries on with the next good sample.
  const ControlOutput next = compensator.Update(in, ts);
  EXPECT_FALSE(next.input_rejected);
  EXPECT_TRUE(std::isfinite(next.torque_nm));
}

// For each way the joint can say its output was not applied (safe state or
// not armed, command rejected, clipped at the torque limit): 1 s of such
// states leaves the weights where they were, although the error grows as it
// does with no torque (the joint stands still while θd moves), while the
// forward pass and the feedback go on. Then an applied state adapts again.
TEST(SrwnnCompensator, WeightsDoNotWindUpWhileTheOutputIsNotApplied) {
  struct Case {
    const char* what;
    Actuation previous;
  };
  const Case cases[] = {{"safe state / not armed", {false, false}},
                        {"command rejected", {false, false}},
                        {"saturated", {true, true}}};
  const double ts = 1e-3;
  for (const Case& c : cases) {
    SrwnnCompensator compensator(PaperParams());
    ControlInput in;
    const auto desired = [](int k) { return 0.05 * std::sin(2.0 * M_PI * k * 1e-3 / 6.0); };
    for (int k = 0; k < 1000; ++k) {  // 1 s of normal operation: the weights move
      in.desired.position_rad = desired(k);
      in.measured_position_rad = 0.9 * desired(k);
      compensator.Update(in, ts);
    }
    const std::vector<double> before = compensator.network().weights();
    ASSERT_GT(compensator.network().WeightNorm(), 0.0) << c.what;
    double torque = 0.0;
    for (int k = 1000; k < 2000; ++k) {  // 1 s not applied: the joint stays put
      in.desired.position_rad = desired(k);
      in.measured_position_rad = 0.9 * desired(1000);
      in.previous = c.previous;
      torque = compensator.Update(in, ts).torque_nm;
    }
    EXPECT_EQ(compensator.network().weights(), before) << c.what;
    EXPECT_GT(std::abs(torque), 0.0) << c.what;  // the law itself still answers
    in.previous = Actuation{};
    compensator.Update(in, ts);
    compensator.Update(in, ts);
    EXPECT_NE(compensator.network().weights(), before) << c.what << ": adapts again when applied";
  }
}

TEST(SrwnnNetwork, SetWeightsOfTheWrongSizeIsAnError) {
  SrwnnNetwork net(HandNetwork(), SrwnnAdaptationParams{});
  try {
    net.set_weights({1.0, 2.0, 3.0});
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "weights has 3 values; the network has 2 product nodes");
  }
}

TEST(SrwnnCompensator, RobustTermAddsSaturatedSignOfFilteredError) {
  SrwnnParams p = PaperParams();
  p.adaptation.learning_rate = 0.0;  // f̂ stays 0: τ = kv·r + εN·sat(r/φ)
  p.robust.gain_nm = 0.2;
  p.robust.boundary_layer_rad_s = 0.01;
  SrwnnCompensator compensator(p);
  ControlInput in;
  in.desired.position_rad = 1e-4;  // first sample: ė = 0, r = Λe = 5e-4
  const ControlOutput out = compensator.Update(in, 1e-3);
  EXPECT_NEAR(out.filtered_error_rad_s, 5e-4, 1e-15);
  EXPECT_NEAR(out.torque_nm, 40.0 * 5e-4 + 0.2 * 5e-4 / 0.01, 1e-12);
}

TEST(SrwnnParams, ValidateNamesArraySizeMismatch) {
  SrwnnParams p = PaperParams();
  p.network.dilation.pop_back();
  try {
    p.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("network.dilation has 9 values, must have 10"),
              std::string::npos)
        << e.what();
  }
  p = PaperParams();
  p.network.dilation[3] = 0.0;
  try {
    p.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("network.dilation[1][1] = 0 must be > 0"),
              std::string::npos)
        << e.what();
  }
}

// ---- input scaling ----------------------------------------------------------

SrwnnNetworkParams RunningPeakNetwork(double memory_s) {
  SrwnnNetworkParams p = HandNetwork();
  p.input_scaling = InputScaling::kRunningPeak;
  p.input_scale.clear();
  p.input_scale_floor = {1e-3, 1e-2};
  p.input_scale_memory_s = memory_s;
  return p;
}

TEST(SrwnnInputScale, FixedScaleIsInputScale) {
  SrwnnNetworkParams p = HandNetwork();
  p.input_scale = {0.5, 4.0};
  SrwnnInputScale scale(p);
  const double v[] = {100.0, -2.0};
  double x[2] = {};
  scale.Apply(v, x, 1e-3);
  EXPECT_DOUBLE_EQ(x[0], 200.0);  // the fixed scale lets x leave [−1, 1]
  EXPECT_DOUBLE_EQ(x[1], -0.5);
  EXPECT_EQ(scale.scales(), (std::vector<double>{0.5, 4.0}));
}

// Bounded: floor ≤ s ≤ max(floor, largest |v| so far) and |x| ≤ 1 on every
// cycle; a larger motion is followed at once, a smaller one at the rate
// exp(−Ts/T_mem); Reset() returns to the floors.
TEST(SrwnnInputScale, RunningPeakStaysBetweenFloorAndLargestSignalAndResets) {
  const double ts = 1e-3;
  const double memory_s = 1.0;
  SrwnnInputScale scale(RunningPeakNetwork(memory_s));
  EXPECT_EQ(scale.scales(), (std::vector<double>{1e-3, 1e-2}));
  double largest = 0.0;
  double x[2] = {};
  const auto check = [&](const double* v) {
    scale.Apply(v, x, ts);
    largest = std::max(largest, std::abs(v[0]));
    ASSERT_GE(scale.scales()[0], 1e-3);
    ASSERT_LE(scale.scales()[0], std::max(1e-3, largest));
    ASSERT_LE(std::abs(x[0]), 1.0);
    ASSERT_EQ(scale.scales()[1], 1e-2);  // a signal that stays below its floor
  };
  for (int k = 0; k < 3000; ++k) {  // 3 s of 0.5 sin(2πt), then a jump to 2
    const double v[] = {0.5 * std::sin(2.0 * M_PI * k * ts), 0.0};
    check(v);
  }
  EXPECT_GT(scale.scales()[0], 0.5 * std::exp(-1.0 / memory_s));  // held over a period
  const double jump[] = {2.0, 1e-3};
  check(jump);
  EXPECT_EQ(scale.scales()[0], 2.0);  // the same cycle
  EXPECT_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(x[1], 0.1);
  const double still[] = {0.0, 0.0};
  for (int k = 0; k < 5000; ++k) check(still);  // 5 T_mem later
  EXPECT_NEAR(scale.scales()[0], 2.0 * std::exp(-5.0), 1e-9);
  for (int k = 0; k < 20000; ++k) check(still);
  EXPECT_EQ(scale.scales()[0], 1e-3);  // decays to the floor, never below
  const double huge[] = {-1e300, 0.0};
  check(huge);
  EXPECT_EQ(x[0], -1.0);
  scale.Reset();
  EXPECT_EQ(scale.scales(), (std::vector<double>{1e-3, 1e-2}));
}

TEST(SrwnnParams, RunningPeakNeedsItsOwnKeysOnly) {
  const auto message = [](const SrwnnNetworkParams& p) {
    try {
      p.Validate();
    } catch (const ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(RunningPeakNetwork(20.0)), "no error");
  SrwnnNetworkParams p = RunningPeakNetwork(0.0);
  EXPECT_EQ(message(p), "network.input_scale_memory_s = 0 must be > 0");
  p = RunningPeakNetwork(20.0);
  p.input_scale_floor = {1e-3};
  EXPECT_EQ(message(p), "network.input_scale_floor has 1 values, must have 2 (one per input)");
  p = RunningPeakNetwork(20.0);
  p.input_scale = {1.0, 1.0};
  EXPECT_EQ(message(p), "network.input_scale is for network.input_scaling = fixed only");
  p = HandNetwork();
  p.input_scale_floor = {1e-3, 1e-2};
  EXPECT_EQ(message(p),
            "network.input_scale_floor is for network.input_scaling = running-peak only");
}

SrwnnParams SelfScalingParams() {
  const CompensatorParams p =
      config::LoadCompensatorFile(std::string(STICTION_CONFIG_DIR) + "/compensators/srwnn.yaml");
  EXPECT_EQ(p.type, "srwnn");
  EXPECT_EQ(p.Get<SrwnnCompensator>().network.input_scaling, InputScaling::kRunningPeak);
  return p.Get<SrwnnCompensator>();
}

// Open loop on θd = 0.5 sin(πt) (T = 2 s, ten times the paper's amplitude) with
// the joint lagging 1e-3 rad behind: the fixed scale of srwnn_paper.yaml puts
// the inputs outside the wavelets' support and the regressor Φ vanishes; the
// running peak keeps every Φ_j ≥ ψ(1/5)^5 ≈ 0.738 (|x| ≤ 1, d = 5), so the
// weight law keeps its gain.
TEST(SrwnnCompensator, SelfScalingKeepsTheRegressorOnTheWaveletsSupport) {
  const double ts = 1e-3;
  SrwnnCompensator paper(PaperParams());
  SrwnnCompensator scaled(SelfScalingParams());
  double smallest_paper = 1.0;
  double smallest_scaled = 1.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * ts;
    ControlInput in;
    in.desired.position_rad = 0.5 * std::sin(M_PI * t);
    in.desired.velocity_rad_s = 0.5 * M_PI * std::cos(M_PI * t);
    in.desired.acceleration_rad_s2 = -0.5 * M_PI * M_PI * std::sin(M_PI * t);
    in.measured_position_rad = in.desired.position_rad - 1e-3;
    paper.Update(in, ts);
    scaled.Update(in, ts);
    if (t < 2.0) continue;  // after one period
    for (double phi : paper.network().product_outputs())
      smallest_paper = std::min(smallest_paper, std::abs(phi));
    for (double phi : scaled.network().product_outputs())
      smallest_scaled = std::min(smallest_scaled, phi);
  }
  EXPECT_LT(smallest_paper, 0.05);
  EXPECT_GE(smallest_scaled, std::pow(MexicanHat(0.2), 5) - 1e-12);
}

// The scales are compensator state: a run after Reset() is bit-identical to
// the first, which is what lets a lane compute the same in process and on a
// DDS node that was reset.
TEST(SrwnnCompensator, ResetRestoresTheInputScales) {
  const double ts = 1e-3;
  SrwnnCompensator compensator(SelfScalingParams());
  const std::vector<double> floors = compensator.input_scale().scales();
  EXPECT_EQ(floors, SelfScalingParams().network.input_scale_floor);
  const auto run = [&] {
    std::vector<double> torques;
    for (int k = 0; k < 3000; ++k) {
      ControlInput in;
      in.desired.position_rad = 0.5 * std::sin(M_PI * k * ts);
      in.desired.velocity_rad_s = 0.5 * M_PI * std::cos(M_PI * k * ts);
      in.measured_position_rad = 0.99 * in.desired.position_rad;
      torques.push_back(compensator.Update(in, ts).torque_nm);
    }
    return torques;
  };
  const std::vector<double> first = run();
  ASSERT_NE(compensator.input_scale().scales(), floors);  // the scales did move
  compensator.Reset();
  EXPECT_EQ(compensator.input_scale().scales(), floors);
  EXPECT_EQ(run(), first);
}

}  // namespace
}  // namespace stiction::core
