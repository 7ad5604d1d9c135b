#include <gtest/gtest.h>

#include "brake/control/reference_speed.hpp"
#include "brake/control/wheel_calibration.hpp"

#include <array>

using brake::control::AxleReading;
using brake::control::ReferenceSpeed;

TEST(ReferenceSpeed, ASlidingAxleDoesNotDragTheReferenceDown) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  const AxleReading rolling[] = {{20.0, false}, {20.0, false}};
  ref.update(rolling, 0.01);
  // One axle locks up and reads 5 m/s: the reference follows the rolling one.
  for (int k = 1; k <= 100; ++k) {
    const double v = 20.0 - 1.0 * k * 0.01;
    const AxleReading readings[] = {{v, false}, {5.0, true}};
    ref.update(readings, 0.01);
  }
  EXPECT_NEAR(ref.speed_mps(), 19.0, 1e-9);
  EXPECT_NEAR(ref.decel_mps2(), 1.0, 0.05);
}

TEST(ReferenceSpeed, FallsNoFasterThanItsLimitWhenAllAxlesReadLowUnflagged) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  const AxleReading start[] = {{20.0, false}};
  ref.update(start, 0.01);
  const AxleReading low[] = {{10.0, false}};
  ref.update(low, 0.01);
  EXPECT_NEAR(ref.speed_mps(), 20.0 - 2.0 * 0.01, 1e-12);
}

TEST(ReferenceSpeed, WithEveryAxleFlaggedItCarriesOnWithTheLastDeceleration) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  double v = 20.0;
  for (int k = 0; k <= 300; ++k, v -= 0.01) {  // 1 m/s^2 for 3 s
    const AxleReading rolling[] = {{v, false}, {v, false}};
    ref.update(rolling, 0.01);
  }
  const double before = ref.speed_mps();
  const double decel = ref.decel_mps2();
  ASSERT_NEAR(decel, 1.0, 0.01);
  for (int k = 0; k < 50; ++k) {
    const AxleReading sliding[] = {{3.0, true}, {2.0, true}};  // both read far too low
    ref.update(sliding, 0.01);
  }
  EXPECT_NEAR(ref.speed_mps(), before - decel * 0.5, 1e-9);
  EXPECT_NEAR(ref.decel_mps2(), decel, 1e-12);  // not updated from flagged readings
}

TEST(ReferenceSpeed, NoReadingHoldsTheReference) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  const AxleReading start[] = {{12.0, false}};
  ref.update(start, 0.01);
  EXPECT_FALSE(ref.update({}, 0.01));
  EXPECT_EQ(ref.speed_mps(), 12.0);
}

// A phonic wheel reads 0 once no tooth passes within its timeout: 90 teeth,
// 50 ms, below 0.58 m/s. The train braking at 0.25 m/s^2 rolls on for 2.3 s;
// the reference falls with it, not at its limit in 0.3 s (the holding brake
// came on at 2 km/h then, and stopped a train at a low level with a jolt).
TEST(ReferenceSpeed, BelowItsSensorsResolutionItFallsWithTheTrainToRest) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  double v = 3.0;
  for (; v > 0.58; v -= 0.25 * 0.01) {
    const AxleReading rolling[] = {{v, false}, {v, false}};
    ref.update(rolling, 0.01);
  }
  ASSERT_NEAR(ref.decel_mps2(), 0.25, 0.01);
  const AxleReading blind[] = {{0.0, false}, {0.0, false}};
  int moving = 0;
  for (int k = 0; k < 400; ++k) {
    ref.update(blind, 0.01);
    EXPECT_FALSE(ref.tracking() && ref.speed_mps() > 0) << k;  // reckoned, nothing to learn from
    moving += ref.speed_mps() > 0;
  }
  EXPECT_NEAR(moving * 0.01, 0.58 / 0.25, 0.05);
  EXPECT_EQ(ref.speed_mps(), 0.0);
  EXPECT_TRUE(ref.tracking());  // at rest the reading is the train's speed again
  // A train not seen to decelerate (creeping at 0.5 m/s) is taken to rest at 0.1 m/s^2.
  ReferenceSpeed creeping(2.0, 1.5, 0.3);
  const AxleReading slow[] = {{0.5, false}};
  for (int k = 0; k < 300; ++k) creeping.update(slow, 0.01);
  moving = 0;
  for (int k = 0; k < 1000; ++k) {
    creeping.update(blind, 0.01);
    moving += creeping.speed_mps() > 0;
  }
  EXPECT_NEAR(moving * 0.01, 0.5 / ReferenceSpeed::kBlindDecelMps2, 0.05);
}

// What the adaptive mode may learn from: the reference is a rolling axle's
// speed within a phonic wheel's jitter; carried on through a slide of every
// axle, or catching up after it at its acceleration limit, it is not.
TEST(ReferenceSpeed, TracksARollingAxleButNotThroughOrJustAfterASlideOfEveryAxle) {
  ReferenceSpeed ref(2.0, 1.5, 0.3);
  double v = 20.0;
  const AxleReading start[] = {{v, false}};
  ref.update(start, 0.01);
  for (int k = 0; k < 100; ++k, v -= 0.01) {
    const double jitter = (k % 2 ? 0.04 : -0.04);  // 4 cm/s either way every period
    const AxleReading rolling[] = {{v + jitter, false}, {v, false}};
    ref.update(rolling, 0.01);
    ASSERT_TRUE(ref.tracking()) << k;
  }
  // Every axle slides for 2 s: the reference carries on at 1 m/s^2 while
  // the train, on a poor rail, decelerates at 0.5 m/s^2.
  for (int k = 0; k < 200; ++k, v -= 0.005) {
    const AxleReading sliding[] = {{v - 3, true}, {v - 4, true}};
    ref.update(sliding, 0.01);
    EXPECT_FALSE(ref.tracking()) << k;
  }
  const double gap_mps = v - ref.speed_mps();
  ASSERT_GT(gap_mps, 0.5);
  // The axles roll again; the reference, the gap low, catches up at 1.5 m/s^2 and tracks once it has.
  int catching_up = 0;
  for (int k = 0; k < 200; ++k, v -= 0.005) {
    const AxleReading rolling[] = {{v, false}, {v, false}};
    ref.update(rolling, 0.01);
    catching_up += !ref.tracking();
  }
  EXPECT_TRUE(ref.tracking());
  EXPECT_NEAR(ref.speed_mps(), v + 0.005, 1e-9);
  // The gap closes at 1.5 + 0.5 m/s^2, to within the tolerance.
  EXPECT_NEAR(catching_up * 0.01, (gap_mps - ReferenceSpeed::kTrackingToleranceMps) / (1.5 + 0.5), 0.02);
}

// ---- wheel diameters -------------------------------------------------------------

using brake::control::WheelCalibration;

namespace {

// Eight axles at `v`, the first worn 3 % (it reads 1/0.97 fast), corrected.
std::array<AxleReading, 8> corrected(WheelCalibration& wheels, double v, bool rolling, double slip_of_last = 0) {
  std::array<AxleReading, 8> axles{};
  for (auto& a : axles) a = {v, false};
  axles[0].speed_mps = v / 0.97;
  axles[7].speed_mps = v * (1 - slip_of_last);
  const std::array<bool, 8> present{true, true, true, true, true, true, true, true};
  wheels.correct(axles, present, rolling);
  return axles;
}

}  // namespace

TEST(WheelCalibration, AWornWheelIsFoundWhileTheWheelsRollAndReadsAsTheOthersAfter) {
  WheelCalibration wheels(0.01);
  const auto first = corrected(wheels, 38.9, true);
  EXPECT_NEAR(first[0].speed_mps, 38.9, 1e-9);  // the first rolling period already calibrates
  EXPECT_NEAR(wheels.ratio(0), 1 / 0.97, 1e-9);
  EXPECT_NEAR(wheels.ratio(3), 1.0, 1e-12);
  // Braking on: the learnt ratio stays and corrects every reading, at any speed.
  for (double v = 38.0; v > 1; v -= 0.1) {
    const auto axles = corrected(wheels, v, false);
    EXPECT_NEAR(axles[0].speed_mps, v, 1e-9);
  }
}

TEST(WheelCalibration, ASlippingOrSlidingAxleIsNotLearntAsAWornWheel) {
  WheelCalibration wheels(0.01);
  corrected(wheels, 30, true);
  // Axle 8 slips 3 % (under the slide thresholds) while braking: not rolling, nothing learnt.
  for (int k = 0; k < 500; ++k) corrected(wheels, 30, false, 0.03);
  EXPECT_NEAR(wheels.ratio(7), 1.0, 1e-12);
  // Rolling by the caller's word but one axle flagged, or 15 % off (more than any two wheels within their wear limits): not learnt either.
  std::array<AxleReading, 8> axles{};
  for (auto& a : axles) a = {30, false};
  axles[7] = {25, true};
  const std::array<bool, 8> all{true, true, true, true, true, true, true, true};
  wheels.correct(axles, all, true);
  for (auto& a : axles) a = {30, false};
  axles[7].speed_mps = 30 * 0.85;
  wheels.correct(axles, all, true);
  // A bogie without a reading this period: the others are corrected, nothing learnt.
  for (auto& a : axles) a = {30, false};
  axles[7].speed_mps = 30 * 0.98;
  std::array<bool, 8> partial = all;
  partial[2] = false;
  wheels.correct(axles, partial, true);
  EXPECT_NEAR(wheels.ratio(7), 1.0, 1e-12);
  // Below 5 m/s pulse timing is coarse: nothing learnt.
  for (auto& a : axles) a = {4, false};
  axles[7].speed_mps = 4 * 0.98;
  wheels.correct(axles, all, true);
  EXPECT_NEAR(wheels.ratio(7), 1.0, 1e-12);
}

TEST(WheelCalibration, AveragesOverItsWindowSoThatNoiseDoesNotMoveIt) {
  WheelCalibration wheels(0.01);
  for (int k = 0; k < 10000; ++k) {
    std::array<AxleReading, 4> axles{{{30.0, false}, {30.0, false}, {30.0, false}, {30.0 + (k % 2 ? 0.03 : -0.03), false}}};
    const std::array<bool, 4> all{true, true, true, true};
    wheels.correct(axles, all, true);
  }
  EXPECT_NEAR(wheels.ratio(3), 1.0, 2e-4);  // +-0.1 % noise averaged out
}
