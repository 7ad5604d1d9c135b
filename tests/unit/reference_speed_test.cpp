#include <gtest/gtest.h>

#include "brake/control/reference_speed.hpp"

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
