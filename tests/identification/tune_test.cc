// The discrete loop margin `stiction tune` constrains, against the closed
// form of the sampled PD loop, and the tuner's gains and bad input.

#include "stiction/identification/tune.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "stiction/core/compensator.h"
#include "stiction/core/errors.h"
#include "stiction/core/srwnn.h"

namespace stiction::identification {
namespace {

constexpr double kInertia = 0.02;  // the nominal joint's M [kg·m²]
constexpr double kTs = 0.001;

core::FeedbackParams Feedback(double lambda, double kv, double filter_hz = 0.0) {
  core::FeedbackParams f;
  f.lambda_per_s = lambda;
  f.kv_nm_s_rad = kv;
  f.error_rate_filter_hz = filter_hz;
  return f;
}

TEST(DiscreteGainMargin, WithoutLambdaTheEdgeIsKvTsOverMEqualTwo) {
  // z² − (1 − a/2)z + a/2, a = kv·Ts/M: the complex pair reaches |z| = 1 at a = 2.
  for (double kv : {5.0, 10.0, 20.0, 40.0}) {
    EXPECT_NEAR(DiscreteGainMargin(Feedback(0.0, kv), kInertia, kTs), 2.0 * kInertia / (kv * kTs),
                1e-6)
        << "kv " << kv;
  }
}

TEST(DiscreteGainMargin, TheShippedPaperGainsSitAtTheEdge) {
  // Λ = 5, kv = 40 on M = 0.02 kg·m² at 1 ms: kv·Ts/M = 2 (pd.yaml's comment).
  EXPECT_NEAR(DiscreteGainMargin(Feedback(5.0, 40.0), kInertia, kTs), 1.0, 0.01);
}

TEST(DiscreteGainMargin, LambdaAndTheRateFilterEatMargin) {
  const double plain = DiscreteGainMargin(Feedback(0.0, 20.0), kInertia, kTs);
  const double with_lambda = DiscreteGainMargin(Feedback(20.0, 20.0), kInertia, kTs);
  EXPECT_LT(with_lambda, plain);
  // The lower the ė filter's cut-off, the more lag and the less margin
  // (measured: kv_edge 39.2, 37.5, 29.7 N·m·s/rad at Λ = 20 and no filter,
  // 100 Hz, 20 Hz).
  const double at_100_hz = DiscreteGainMargin(Feedback(20.0, 20.0, 100.0), kInertia, kTs);
  const double at_20_hz = DiscreteGainMargin(Feedback(20.0, 20.0, 20.0), kInertia, kTs);
  EXPECT_LT(at_100_hz, with_lambda);
  EXPECT_LT(at_20_hz, at_100_hz);
  EXPECT_NEAR(at_20_hz * 20.0, 29.72, 0.05);
}

TEST(DiscreteGainMargin, AnUnstableLoopHasAMarginBelowOne) {
  const double margin = DiscreteGainMargin(Feedback(0.0, 80.0), kInertia, kTs);
  EXPECT_NEAR(margin, 0.5, 1e-6);
}

// The largest root magnitude of (z − 1)·z^(d+1) + (a/2)(z + 1): the loop
// τ = kv·ė on M θ̈ = τ with the torque applied d periods late, a = kv·Ts/M,
// the marginal root z = 1 of the unfed position taken out.
double DelayedLoopRadius(double a, int d) {
  // Monic, degree d + 2: z^(d+2) − z^(d+1) + (a/2)·z + a/2.
  const int n = d + 2;
  Eigen::VectorXd low = Eigen::VectorXd::Zero(n);  // coefficients of z^0 … z^(n−1)
  low(0) = a / 2.0;
  low(1) += a / 2.0;
  low(n - 1) += -1.0;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  companion.bottomLeftCorner(n - 1, n - 1).setIdentity();
  companion.col(n - 1) = -low;
  return Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues().cwiseAbs().maxCoeff();
}

// a at the stability edge of DelayedLoopRadius, by bisection.
double DelayedLoopEdge(int d) {
  double stable = 0.0;
  double unstable = 4.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (stable + unstable);
    (DelayedLoopRadius(mid, d) <= 1.0 ? stable : unstable) = mid;
  }
  return stable;
}

TEST(DiscreteGainMargin, ACommandDelayMovesTheEdgeToThatOfTheDelayedPolynomial) {
  EXPECT_NEAR(DelayedLoopEdge(0), 2.0, 1e-9);  // the closed form above
  const double kv = 10.0;
  double previous = 2.0 * kInertia / (kv * kTs);
  for (int d : {1, 2, 3}) {
    const double edge = DelayedLoopEdge(d);
    const double margin = DiscreteGainMargin(Feedback(0.0, kv), kInertia, kTs, d);
    EXPECT_NEAR(margin, edge * kInertia / (kv * kTs), 1e-6) << "delay " << d;
    EXPECT_LT(margin, previous) << "delay " << d;  // every period of delay costs margin
    previous = margin;
  }
  // One period of delay: z³ − z² + c·z + c, c = a/2, has a pair on |z| = 1
  // where c² − 1 = −2c (Schur–Cohn), c = √2 − 1: a = 2(√2 − 1) = 0.828, 0.41
  // of the undelayed edge.
  EXPECT_NEAR(DelayedLoopEdge(1), 2.0 * (std::sqrt(2.0) - 1.0), 1e-9);
}

TEST(DiscreteGainMargin, TheShippedPaperGainsAreUnstableWithOnePeriodOfDelay) {
  // On the edge without delay (above); a period of delay leaves 0.41 of it.
  EXPECT_LT(DiscreteGainMargin(Feedback(5.0, 40.0), kInertia, kTs, 1), 0.45);
}

TEST(DiscreteGainMargin, ADelayOutsideItsRangeIsRefusedByName) {
  for (int d : {-1, kMaxCommandDelayPeriods + 1}) {
    try {
      DiscreteGainMargin(Feedback(5.0, 40.0), kInertia, kTs, d);
      ADD_FAILURE() << "delay " << d << " accepted";
    } catch (const core::ValidationError& e) {
      EXPECT_EQ(e.key(), "command_delay_periods");
    }
  }
}

TEST(TunableGains, PdHasLambdaAndKvWithinTheValidationRanges) {
  const auto gains = TunableGains(
      core::CompensatorParams::Of<core::PdCompensator>(Feedback(5.0, 40.0)), kInertia, kTs, 1.0);
  ASSERT_EQ(gains.size(), 2u);
  EXPECT_EQ(gains[0].key, "feedback.lambda_per_s");
  EXPECT_EQ(gains[1].key, "feedback.kv_nm_s_rad");
  EXPECT_GT(gains[1].lower, 0.0);                          // validation: kv > 0
  EXPECT_DOUBLE_EQ(gains[1].upper, 2.0 * kInertia / kTs);  // the edge at Λ = 0
  EXPECT_DOUBLE_EQ(gains[0].upper, 0.1 / kTs);
}

TEST(TunableGains, AnOpenLoopProfileHasNone) {
  EXPECT_TRUE(TunableGains(core::CompensatorParams::Of<core::TorqueProfileCompensator>({}),
                           kInertia, kTs, 1.0)
                  .empty());
}

}  // namespace
}  // namespace stiction::identification
