// The adaptive mode's estimator against trains whose gain and disturbance are
// known: a = k u + d integrated exactly, sampled every 10 ms as the gateway does.
#include <gtest/gtest.h>

#define EIGEN_RUNTIME_NO_MALLOC
#include <Eigen/Core>

#include <cmath>
#include <cstdio>

#include "brake/control/gain_disturbance_estimator.hpp"
#include "brake/plant/gaussian_noise.hpp"

namespace bc = brake::control;

namespace {

constexpr double kDt = 0.01;

// A brake build-up: u rises to 1 m/s^2 over 1.5 s after a 0.3 s dead time, then holds.
double build_up(double t) { return std::clamp((t - 0.3) / 1.5, 0.0, 1.0); }

struct Truth {
  double gain, disturbance;
};

// Estimates after `seconds` of braking a train with gain k and disturbance d,
// speed noise `noise_mps`, told the reading's noise is `speed_sd_mps`.
Truth estimate(double k, double d, double seconds, double noise_mps, std::uint64_t seed = 1,
               double speed_sd_mps = std::nan("")) {
  bc::GainDisturbanceEstimator e(bc::GainDisturbanceConfig{}, kDt);
  brake::plant::GaussianNoise noise(seed);
  double v = 30, t = 0;
  e.reset(v, 0);
  Eigen::internal::set_is_malloc_allowed(false);  // the estimator allocates nothing
  while (t < seconds) {
    // Exact over the step: u is linear in it, so the speed falls by the mean deceleration.
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= (k * 0.5 * (u0 + u1) + d) * kDt;
    t += kDt;
    e.update(v + noise_mps * noise(), u1, 0, kDt, true, speed_sd_mps);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  return {e.gain(), e.disturbance_mps2()};
}

}  // namespace

TEST(GainDisturbanceEstimator, OneBuildUpGivesTheDecelerationAtEveryLevel) {
  for (const auto& [k, d] : {Truth{0.7, 0.0}, Truth{1.4, 0.0}, Truth{1.0, 0.2}, Truth{1.0, -0.25}, Truth{0.8, 0.15}}) {
    // After one build-up to a held level, what the train does at that level is known exactly ...
    const auto r = estimate(k, d, 6, 0);
    EXPECT_NEAR(r.gain + r.disturbance, k + d, 0.005) << k << " " << d;
    // ... and at 0.6 of it within 10 % of what a lumped beta would be wrong by there (0.4 |k - 1|).
    const double lumped_error = 0.4 * std::abs(k - 1);
    EXPECT_NEAR(0.6 * r.gain + r.disturbance, 0.6 * k + d, 0.1 * lumped_error + 0.005) << k << " " << d;
  }
}

TEST(GainDisturbanceEstimator, SpeedNoiseMovesTheEstimateLittle) {
  // The bench's 3 mm/s at every 10 ms reading, over eight seeds.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const auto r = estimate(0.75, 0.1, 6, 0.003, seed);
    EXPECT_NEAR(r.gain, 0.75, 0.03) << seed;
    EXPECT_NEAR(r.disturbance, 0.1, 0.03) << seed;
  }
}

// Pads 1.4 times as strong as the model, under a bench's ideal sensors
// (1 mm/s). Told the reading is that quiet, the estimate is weighed by the
// model's part of its noise alone and knows k sooner in the build-up (0.4 s
// into it by a tenth, 0.171 against 0.189 on seed 1): there the correction
// still has time to reach the cylinders. Told it is a fleet train's phonic
// wheels (18 mm/s a sample), it is weighed as when it is told nothing,
// which the estimate was tuned on.
TEST(GainDisturbanceEstimator, AQuietSpeedReadingIsTrustedMoreThanAFleetTrains) {
  const double at_s = 0.7;  // 0.4 s into build_up()'s ramp
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const double quiet = std::abs(estimate(1.4, 0, at_s, 0.001, seed, 0.001).gain - 1.4);
    const double unknown = std::abs(estimate(1.4, 0, at_s, 0.001, seed).gain - 1.4);
    const double fleet = std::abs(estimate(1.4, 0, at_s, 0.001, seed, 0.018).gain - 1.4);
    EXPECT_LT(quiet, 0.95 * unknown) << seed;
    EXPECT_NEAR(fleet, unknown, 0.02 * unknown) << seed;
  }
}

// How far d strays from the truth in the first 3 s of a build-up on a downhill
// line (k = 1, d = -0.1) when the first speed sample is off by `offset_mps`.
double disturbance_stray(const bc::GainDisturbanceConfig& config, double offset_mps, bc::GainDisturbance& end) {
  bc::GainDisturbanceEstimator e(config, kDt);
  double v = 30, t = 0;
  e.reset(v + offset_mps, 0);
  double worst = 0;
  while (t < 3) {
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= (0.5 * (u0 + u1) - 0.1) * kDt;
    t += kDt;
    e.update(v, u1, 0, kDt);
    worst = std::max(worst, std::abs(e.disturbance_mps2() + 0.1));
  }
  end = {e.gain(), e.disturbance_mps2()};
  return worst;
}

// The filter starts from one speed sample. A sample 2 cm/s off (a phonic
// wheel's jitter) fades through the filter as exp(-lambda t); read as a
// disturbance while d's regressor is still small, it made d -0.7 m/s^2 in the
// first 0.1 s of a fleet train's stop and the correction take force away
// during the build-up. As a start term of its own it moves d little.
TEST(GainDisturbanceEstimator, AnOffFirstSpeedSampleDoesNotPassForADisturbance) {
  bc::GainDisturbanceConfig without_start;
  without_start.initial_start_sd_mps2 = 1e-9;  // the start term left out: a filter of k and d alone
  for (const double offset_mps : {-0.02, 0.02}) {
    bc::GainDisturbance end, end_without;
    const double stray = disturbance_stray(bc::GainDisturbanceConfig{}, offset_mps, end);
    const double stray_without = disturbance_stray(without_start, offset_mps, end_without);
    std::printf("offset %+.2f m/s: d strays %.3f, without the start term %.3f\n", offset_mps, stray, stray_without);
    EXPECT_LT(stray, 0.5 * stray_without) << offset_mps;
    EXPECT_NEAR(end.gain, 1.0, 0.03) << offset_mps;
    EXPECT_NEAR(end.disturbance_mps2, -0.1, 0.03) << offset_mps;
  }
}

TEST(GainDisturbanceEstimator, TheCommandMakesTheTargetAndIsCertainOnlyOnceExcited) {
  bc::GainDisturbanceEstimator e(bc::GainDisturbanceConfig{}, kDt);
  e.reset(30, 0);
  const double sd_before = e.command_sd(1.0);
  double v = 30, t = 0;
  while (t < 6) {
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= (0.8 * 0.5 * (u0 + u1) + 0.1) * kDt;
    t += kDt;
    e.update(v, u1, 0, kDt);
  }
  // With k = 0.8 and d = 0.1, a target of 1.0 m/s^2 needs u = (1.0 - 0.1) / 0.8.
  EXPECT_NEAR(e.bounded(0.5, 2.0, 1.0).nominal_for(1.0), 1.125, 0.01);
  EXPECT_GT(sd_before, 0.2);
  EXPECT_LT(e.command_sd(1.0), 0.05);
  // Bounded: a gain it may not believe is clamped.
  EXPECT_NEAR(e.bounded(0.9, 2.0, 1.0).nominal_for(1.0), (1.0 - e.disturbance_mps2()) / 0.9, 1e-12);
}

namespace {

// A blended stop from high speed: ED (0.3 m/s^2 of u, its capability there)
// builds up in 0.3 s, EP (the other 0.7) after the cylinders' dead time over
// 1.5 s; then ED's share grows to 0.6 over 2..10 s (its capability as the
// train slows). Pads stronger than the model (EP's gain 1.3), a traction unit
// whose feedback reads 9 % high (ED's gain 0.92), d = 0.05. What the estimate
// says the train does on EP alone (the hand-over at the end of the stop)
// against the truth, 1.3 u + d. Told nothing of ED's part, it is the model
// with one gain for both.
double all_ep_error(bool told_ed) {
  bc::GainDisturbanceEstimator e(bc::GainDisturbanceConfig{}, kDt);
  auto ed_share = [](double at) { return 0.3 + 0.3 * std::clamp((at - 2) / 8, 0.0, 1.0); };
  auto ed = [&](double at) { return std::min(at / 0.3, 1.0) * ed_share(at); };
  auto ep = [&](double at) { return build_up(at) * (1 - ed_share(at)); };
  auto a = [&](double at) { return 1.3 * ep(at) + 0.92 * ed(at) + 0.05; };
  double v = 30, t = 0;
  e.reset(v, 0);
  Eigen::internal::set_is_malloc_allowed(false);
  while (t < 12) {
    v -= 0.5 * (a(t) + a(t + kDt)) * kDt;
    t += kDt;
    e.update(v, ep(t) + ed(t), told_ed ? ed(t) : 0.0, kDt);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const auto now = e.bounded(0.5, 2.0, 1.0);
  return now.gain_at(0) + now.disturbance_mps2 - 1.35;
}

}  // namespace

// One gain for both is right at the share it was learnt at only: at the
// hand-over it is wrong by the difference of the gains times EP's new share.
// ED's gain of its own is learnt mostly in the build-up, where ED is there
// before EP; a slow change of the share looks much like a gradient's.
TEST(GainDisturbanceEstimator, EdAndEpHaveGainsOfTheirOwnLearntAsEdsShareChanges) {
  const double error = all_ep_error(true);
  const double one_gain_error = all_ep_error(false);
  std::printf("on EP alone the estimate is off by %+.3f m/s^2, with one gain for both %+.3f\n", error, one_gain_error);
  EXPECT_LT(one_gain_error, -0.15);  // about (1.3 - 0.92) x 0.6, the share it ends at
  EXPECT_LT(std::abs(error), 0.5 * std::abs(one_gain_error));  // measured: -0.084 against -0.230
}

namespace {

// How far d trails a gradient that starts to change at 0.06 m/s^3 (30 per
// mille over 5 s at 70 km/h) once the build-up is over, after 5 s of the ramp.
double ramp_lag(const bc::GainDisturbanceConfig& config, bool hold_rate) {
  bc::GainDisturbanceEstimator e(config, kDt);
  double v = 30, t = 0;
  e.reset(v, 0);
  if (hold_rate) e.hold_rate();
  auto d = [](double at) { return 0.06 * std::max(0.0, at - 3); };
  while (t < 8) {
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= (0.5 * (u0 + u1) + 0.5 * (d(t) + d(t + kDt))) * kDt;
    t += kDt;
    e.update(v, u1, 0, kDt);
  }
  return d(t) - e.disturbance_mps2();
}

}  // namespace

// A random walk trails a ramp by the ramp's rate times how long the filter
// takes to believe a change; d's rate as a state of its own closes that lag.
TEST(GainDisturbanceEstimator, ARampingDisturbanceIsFollowedByItsRate) {
  bc::GainDisturbanceConfig walk_only;
  walk_only.rate_walk_mps3_per_sqrt_s = 0;
  walk_only.initial_rate_sd_mps3 = 0;
  const double lag = ramp_lag(bc::GainDisturbanceConfig{}, false);
  const double lag_walk_only = ramp_lag(walk_only, false);
  std::printf("d behind a 0.06 m/s^3 ramp after 5 s: %.3f, as a random walk alone %.3f\n", lag, lag_walk_only);
  EXPECT_GT(lag_walk_only, 0.03);
  EXPECT_LT(std::abs(lag), 0.4 * lag_walk_only);  // measured: -0.012 against 0.032
  // Held (after a slide), the rate is no state any longer: d is the random walk alone.
  EXPECT_NEAR(ramp_lag(bc::GainDisturbanceConfig{}, true), lag_walk_only, 1e-9);
}

// A slide: for 2 s the rail, not the cylinders, sets the deceleration (0.5
// m/s^2 under u = 1), and the estimate holds. What the filters took in of it
// must not read as a weak train once it learns again: they start afresh.
TEST(GainDisturbanceEstimator, ASlideLeavesNothingInTheEstimateWhenItLearnsAgain) {
  bc::GainDisturbanceEstimator e(bc::GainDisturbanceConfig{}, kDt);
  double v = 30, t = 0;
  e.reset(v, 0);
  double worst_after = 0;
  while (t < 9) {
    const bool slides = t >= 4 && t < 6;
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= (slides ? 0.5 : 0.5 * (u0 + u1)) * kDt;
    t += kDt;
    e.update(v, u1, 0, kDt, !slides);
    if (t >= 6) worst_after = std::max(worst_after, std::abs(e.gain() + e.disturbance_mps2() - 1.0));
  }
  std::printf("the deceleration at u = 1 after the slide is off by at most %.3f\n", worst_after);
  EXPECT_LT(worst_after, 0.02);
}

// Before a slide is flagged the axles creep: they fall behind the train, and
// read as a train braking harder than its force says. Rolled back, at the
// flag, to what it held a second before, the estimate is the train's again.
TEST(GainDisturbanceEstimator, RolledBackToBeforeACreepTheEstimateIsTheTrainsAgain) {
  const auto worst_after_slide = [](bool roll_back) {
    bc::GainDisturbanceEstimator e(bc::GainDisturbanceConfig{}, kDt);
    double train = 30, slip = 0, t = 0, worst = 0;
    e.reset(train, 0);
    auto before_creep = e;
    while (t < 9) {
      const double u0 = build_up(t), u1 = build_up(t + kDt);
      train -= 0.5 * (u0 + u1) * kDt;
      t += kDt;
      const bool creeps = t > 3 && t <= 3.5, slides = t > 3.5 && t <= 4.5;
      slip = creeps ? slip + 0.8 * kDt : slides ? slip : 0.0;  // 0.8 m/s^2 faster than the train
      if (std::abs(t - 2.5) < kDt / 2) before_creep = e;
      if (roll_back && std::abs(t - 3.5 - kDt) < kDt / 2) {
        e.roll_back(before_creep);
        EXPECT_EQ(e.gain(), before_creep.gain());
        EXPECT_EQ(e.disturbance_mps2(), before_creep.disturbance_mps2());
      }
      e.update(train - slip, u1, 0, kDt, !slides);
      if (t > 4.5) worst = std::max(worst, std::abs(e.gain() + e.disturbance_mps2() - 1.0));
    }
    return worst;
  };
  const double rolled_back = worst_after_slide(true), kept = worst_after_slide(false);
  std::printf("the deceleration at u = 1 after the slide is off by at most %.3f rolled back, %.3f kept\n",
              rolled_back, kept);
  EXPECT_LT(rolled_back, 0.02);
  EXPECT_GT(kept, 0.2);
}

namespace {

// How much the command for 1 m/s^2 wanders over 5-20 s of a steady brake
// (k = 1, d = 0) under white speed noise of `noise_mps` (5 mm/s unless said),
// the filter at `lambda_per_s`, told the reading's noise is `speed_sd_mps`.
double command_wander(double lambda_per_s, double speed_noise_mps, double noise_mps = 0.005,
                      double speed_sd_mps = std::nan("")) {
  bc::GainDisturbanceConfig config;
  config.lambda_per_s = lambda_per_s;
  config.speed_noise_mps = speed_noise_mps;
  bc::GainDisturbanceEstimator e(config, kDt);
  brake::plant::GaussianNoise noise(3);
  double v = 30, t = 0, sum = 0, sum_sq = 0;
  int n = 0;
  e.reset(v, 0);
  while (t < 20) {
    const double u0 = build_up(t), u1 = build_up(t + kDt);
    v -= 0.5 * (u0 + u1) * kDt;
    t += kDt;
    e.update(v + noise_mps * noise(), u1, 0, kDt, true, speed_sd_mps);
    if (t < 5) continue;
    const double command = e.bounded(0.5, 2.0, 1.0).nominal_for(1.0);
    sum += command;
    sum_sq += command * command;
    ++n;
  }
  return std::sqrt(std::max(0.0, sum_sq / n - (sum / n) * (sum / n)));
}

}  // namespace

// y = lambda (v_f - v) carries the speed's noise times lambda: weighed so, a
// filter twice as fast wanders about as much as the slower one (valve wear
// alike), where weighed as a fixed measurement noise it wanders more.
TEST(GainDisturbanceEstimator, AFasterFilterIsNotTrustedMoreThanItsNoise) {
  const bc::GainDisturbanceConfig defaults;
  const double slow = command_wander(2.0, defaults.speed_noise_mps);
  const double fast = command_wander(4.0, defaults.speed_noise_mps);
  const double fast_fixed_noise = command_wander(4.0, defaults.speed_noise_mps / 2);  // 0.02 m/s^2 as at lambda 2
  std::printf("command's wander at lambda 2: %.4f, at 4: %.4f, at 4 with the noise of 2: %.4f m/s^2\n", slow, fast,
              fast_fixed_noise);
  EXPECT_LT(fast, 1.3 * slow);
  EXPECT_GT(fast_fixed_noise, 1.3 * fast);
}

// Phonic wheels of 45 teeth read twice a fleet train's noise (36 mm/s a
// sample). Told so, the estimate weighs the speed by it and its command
// wanders less than weighed as a fleet train's (0.027 against 0.035 m/s^2):
// on 300 fleet trains with such wheels the valves took 629 actions at p50
// against 991, and the largest difference after the build-up was 0.081 at
// p95 against 0.096.
TEST(GainDisturbanceEstimator, ANoisyReadingIsTrustedLess) {
  const bc::GainDisturbanceConfig defaults;
  const double told = command_wander(defaults.lambda_per_s, defaults.speed_noise_mps, 0.036, 0.036);
  const double untold = command_wander(defaults.lambda_per_s, defaults.speed_noise_mps, 0.036);
  std::printf("command's wander under 36 mm/s: told it %.4f, told nothing %.4f m/s^2\n", told, untold);
  EXPECT_LT(told, 0.8 * untold);
}
