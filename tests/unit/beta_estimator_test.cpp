#include <gtest/gtest.h>

#include <cmath>

#include "brake/control/beta_estimator.hpp"

using brake::control::BetaEstimator;

namespace {

// A train decelerating under a nominal deceleration u and a disturbance
// beta(t) = beta0 + rate*t:  dv/dt = -(u + beta(t)).
struct BrakingRun {
  double lambda, u, beta0, rate, v0;
  double speed(double t) const { return v0 - (u + beta0) * t - 0.5 * rate * t * t; }
  // beta filtered by lambda/(s+lambda) from a zero start: the analytic beta_hat.
  double analytic(double t) const {
    const double e = std::exp(-lambda * t);
    return beta0 * (1 - e) + rate * (t - (1 - e) / lambda);
  }
  double estimate(double t_end, double dt) const {
    BetaEstimator est(lambda);
    est.reset(speed(0), u);
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int k = 1; k <= steps; ++k) est.update(speed(k * dt), u, dt);
    return est.beta_hat();
  }
};

}  // namespace

TEST(BetaEstimator, StartsAtZeroAtBrakeInitiation) {
  BetaEstimator est(1.0);
  est.reset(30.0, 0.9);
  EXPECT_DOUBLE_EQ(est.beta_hat(), 0.0);
}

TEST(BetaEstimator, ConstantDisturbanceMatchesTheAnalyticSolutionExactly) {
  // Friction 0.5 against a 0.36 preset: about +0.4 m/s^2 more than nominal.
  const BrakingRun run{.lambda = 1.0, .u = 1.0, .beta0 = 0.4, .rate = 0, .v0 = 38.9};
  BetaEstimator est(run.lambda);
  est.reset(run.speed(0), run.u);
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 0.01;
    est.update(run.speed(t), run.u, 0.01);
    ASSERT_NEAR(est.beta_hat(), run.analytic(t), 1e-9) << "t = " << t;
  }
  EXPECT_NEAR(est.beta_hat(), 0.4, 0.4 * std::exp(-10.0) + 1e-9);
}

TEST(BetaEstimator, NegativeDisturbanceUphillIsEstimatedNegative) {
  // 25 per mille uphill helps braking: beta = +g*sin(atan(0.025)) = +0.245 m/s^2;
  // a downhill one the opposite. Sign follows Eq. (5): beta = -dv/dt - F/M.
  const BrakingRun downhill{.lambda = 2.0, .u = 1.0, .beta0 = -0.245, .rate = 0, .v0 = 20};
  EXPECT_NEAR(downhill.estimate(5.0, 0.01), -0.245 * (1 - std::exp(-10.0)), 1e-9);
}

TEST(BetaEstimator, RampDisturbanceFollowsTheAnalyticSolution) {
  const BrakingRun run{.lambda = 1.0, .u = 0.9, .beta0 = 0.1, .rate = 0.02, .v0 = 35};
  for (double t : {0.5, 2.0, 5.0, 10.0}) EXPECT_NEAR(run.estimate(t, 0.01), run.analytic(t), 1e-6) << t;
  // After the transient a ramp is tracked with the filter's lag rate/lambda.
  EXPECT_NEAR(run.estimate(10.0, 0.01), 0.1 + 0.02 * 10 - 0.02 / 1.0, 1e-3);
}

TEST(BetaEstimator, IndependentOfTheStepSize) {
  const BrakingRun run{.lambda = 1.5, .u = 1.1, .beta0 = -0.2, .rate = 0.03, .v0 = 30};
  const double reference = run.estimate(6.0, 0.001);
  EXPECT_NEAR(run.estimate(6.0, 0.010), reference, 1e-6);
  EXPECT_NEAR(run.estimate(6.0, 0.050), reference, 1e-5);
  EXPECT_NEAR(run.estimate(6.0, 0.100), reference, 1e-4);
}
