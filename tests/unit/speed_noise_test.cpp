// The speed reading's noise, measured from the reading of a braking train.
#include <gtest/gtest.h>

#include <cmath>

#include "brake/control/speed_noise.hpp"
#include "brake/plant/gaussian_noise.hpp"

namespace bc = brake::control;

namespace {

constexpr double kDt = 0.01;  // the gateway's period

// A service brake from 30 m/s: the deceleration rises at 1 m/s^3 to 1 m/s^2.
double speed_at(double t) {
  const double ramp_end = 1.0;
  return t < ramp_end ? 30 - 0.5 * t * t : 30 - 0.5 * ramp_end - (t - ramp_end);
}

double measured(double noise_mps, double from_s, double to_s, std::uint64_t seed = 1) {
  bc::SpeedNoise n(kDt, 1.0);
  brake::plant::GaussianNoise noise(seed);
  for (double t = from_s; t < to_s; t += kDt) n.update(speed_at(t) + noise_mps * noise(), true);
  return n.sd_mps();
}

}  // namespace

// A bench's ideal sensors and a fleet train's phonic wheels, over the
// build-up's first 0.6 s (the cylinders' dead time and a little): each as
// it is, within a fifth, on every seed.
TEST(SpeedNoise, AReadingsNoiseIsMeasuredByTheTimeTheCylindersForceArrives) {
  for (const double noise_mps : {0.001, 0.018})
    for (std::uint64_t seed = 1; seed <= 8; ++seed)
      EXPECT_NEAR(measured(noise_mps, 0, 0.6, seed), noise_mps, 0.2 * noise_mps) << noise_mps << " " << seed;
}

// The second difference sees a train's jerk times the period squared,
// 0.1 mm/s: through the build-up it reads as 0.04 mm/s of noise, a
// twenty-fifth of the bench's quietest sensors.
TEST(SpeedNoise, TheTrainsOwnDecelerationIsNotNoise) {
  EXPECT_LT(measured(0, 0.5, 1.0), 5e-5);
  EXPECT_LT(measured(0, 0, 3), 5e-5);
}

// Without a usable reading (no rolling axle, one leaving the mean) the
// differences start again: a step across the gap is no noise.
TEST(SpeedNoise, AGapStartsTheDifferencesAgain) {
  bc::SpeedNoise n(kDt, 1.0);
  n.update(20, true);
  n.update(20, true);
  EXPECT_TRUE(std::isnan(n.sd_mps()));
  n.update(20, true);
  EXPECT_EQ(n.sd_mps(), 0);
  n.update(0, false);
  for (int i = 0; i < 10; ++i) n.update(19, true);
  EXPECT_EQ(n.sd_mps(), 0);
  n.update(std::nan(""), true);  // not finite: as unusable
  for (int i = 0; i < 10; ++i) n.update(18, true);
  EXPECT_EQ(n.sd_mps(), 0);
}

// After its memory the mean becomes an exponential one: a reading that
// grows quiet (or noisy) is followed within a few memories.
TEST(SpeedNoise, ItFollowsAReadingWhoseNoiseChanges) {
  bc::SpeedNoise n(kDt, 1.0);
  brake::plant::GaussianNoise noise(2);
  double t = 0;
  for (; t < 5; t += kDt) n.update(speed_at(t) + 0.018 * noise(), true);
  EXPECT_NEAR(n.sd_mps(), 0.018, 0.005);
  for (; t < 9; t += kDt) n.update(speed_at(t) + 0.001 * noise(), true);
  EXPECT_LT(n.sd_mps(), 0.0035);
}
