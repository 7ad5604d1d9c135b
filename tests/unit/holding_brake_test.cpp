// The holding brake's state machine: held below its speed with a demand,
// kept after the release until traction carries the train, and a train that
// moves while held is rolling back.
#include <gtest/gtest.h>

#include "brake/control/holding_brake.hpp"

namespace bc = brake::control;

namespace {
constexpr double kDt = 0.01;
}  // namespace

TEST(HoldingBrake, HoldsAfterTheReleaseUntilTractionThatCarriesTheTrain) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt);
  h.update(true, 2.0, false, 0, 30e3);
  EXPECT_FALSE(h.holding());  // moving: not yet
  h.update(true, 0.1, false, 0, 30e3);
  EXPECT_TRUE(h.holding());   // below 0.5 km/h with a demand
  for (int k = 0; k < 6000; ++k) h.update(false, 0, false, 0, 30e3);
  EXPECT_TRUE(h.holding());   // released, no traction: held, a minute on
  // Traction asked for, but not yet the effort that holds the train: still held ...
  for (int k = 0; k < 100; ++k) h.update(false, 0, true, 20e3, 30e3);
  EXPECT_TRUE(h.holding());
  // ... until it is there.
  h.update(false, 0, true, 31e3, 30e3);
  EXPECT_FALSE(h.holding());
}

TEST(HoldingBrake, WithoutAReportOfTractiveEffortTheHoldGivesWayAfterTheReleaseTime) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt);  // 3 s
  h.update(true, 0, false, 0, 30e3);
  for (int k = 0; k < 290; ++k) h.update(false, 0, true, 0, 30e3);
  EXPECT_TRUE(h.holding());
  for (int k = 0; k < 20; ++k) h.update(false, 0, true, 0, 30e3);
  EXPECT_FALSE(h.holding());
  // A demand that still stands keeps the hold, traction or not.
  bc::HoldingBrake demanded(bc::HoldingConfig{}, kDt);
  demanded.update(true, 0, false, 0, 0);
  for (int k = 0; k < 1000; ++k) demanded.update(true, 0, true, 1e6, 0);
  EXPECT_TRUE(demanded.holding());
}

TEST(HoldingBrake, MovingOnceAtRestIsARollBackUntilTractionIsAskedFor) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt);
  h.update(true, 0.12, false, 0, 0);  // held while still rolling to a stop: no roll-back
  h.update(true, 0.05, false, 0, 0);
  EXPECT_FALSE(h.rollback());
  h.update(false, 0.0, false, 0, 0);  // at rest
  h.update(false, 0.02, false, 0, 0); // below 0.1 km/h: still at rest
  EXPECT_FALSE(h.rollback());
  h.update(false, 0.05, false, 0, 0); // 0.18 km/h: rolling
  EXPECT_TRUE(h.rollback());
  EXPECT_TRUE(h.holding());
  h.update(false, 0.0, false, 0, 0);
  EXPECT_TRUE(h.rollback());          // latched
  h.update(false, 0.0, true, 0, 0);
  EXPECT_FALSE(h.rollback());         // the driver acts
}
