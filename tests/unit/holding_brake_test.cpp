// The holding brake's state machine: held below its speed with a demand,
// kept after the release until traction carries the train, and a train that
// moves while held is rolling back; when its pressure is sent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "brake/control/holding_brake.hpp"

namespace bc = brake::control;

namespace {
constexpr double kDt = 0.01;
constexpr double kDecel = 0.5;
constexpr double kDeadTimeS = 0.3, kTauS = 0.5;  // the cylinders' model
constexpr double kHoldingDecel = 0.66;           // 70 % of a full service of 0.94 m/s^2 at rest

// On the flat the friction brake does all the braking.
bc::HoldingBrake::Inputs flat(bool braking, double speed_mps, bool traction_requested, double tractive_n,
                              double needed_n, double decel_mps2 = kDecel) {
  return {.braking = braking,
          .speed_mps = speed_mps,
          .decel_mps2 = decel_mps2,
          .friction_decel_mps2 = decel_mps2,
          .traction_requested = traction_requested,
          .tractive_n = tractive_n,
          .needed_n = needed_n,
          .holding_decel_mps2 = kHoldingDecel};
}

// Held at `speed` slowing at `decel`, the friction brake giving `friction` of
// it: how long after the hold the holding pressure is due.
double due_after_s(double speed, double decel, double friction) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  for (int k = 0; k < 1000; ++k, speed = std::max(0.0, speed - decel * kDt)) {
    auto in = flat(true, speed, false, 0, 0, decel);
    in.friction_decel_mps2 = friction;
    h.update(in);
    if (h.pressure_due()) return k * kDt;
  }
  return -1;
}
}  // namespace

TEST(HoldingBrake, HoldsAfterTheReleaseUntilTractionThatCarriesTheTrain) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  h.update(flat(true, 2.0, false, 0, 30e3));
  EXPECT_FALSE(h.holding());  // moving: not yet
  h.update(flat(true, 0.1, false, 0, 30e3));
  EXPECT_TRUE(h.holding());   // below 0.5 km/h with a demand
  for (int k = 0; k < 6000; ++k) h.update(flat(false, 0, false, 0, 30e3));
  EXPECT_TRUE(h.holding());   // released, no traction: held, a minute on
  // Traction asked for, but not yet the effort that holds the train: still held ...
  for (int k = 0; k < 100; ++k) h.update(flat(false, 0, true, 20e3, 30e3));
  EXPECT_TRUE(h.holding());
  // ... until it is there.
  h.update(flat(false, 0, true, 31e3, 30e3));
  EXPECT_FALSE(h.holding());
}

TEST(HoldingBrake, WithoutAReportOfTractiveEffortTheHoldGivesWayAfterTheReleaseTime) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);  // 3 s
  h.update(flat(true, 0, false, 0, 30e3));
  for (int k = 0; k < 290; ++k) h.update(flat(false, 0, true, 0, 30e3));
  EXPECT_TRUE(h.holding());
  for (int k = 0; k < 20; ++k) h.update(flat(false, 0, true, 0, 30e3));
  EXPECT_FALSE(h.holding());
  // A demand that still stands keeps the hold, traction or not.
  bc::HoldingBrake demanded(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  demanded.update(flat(true, 0, false, 0, 0));
  for (int k = 0; k < 1000; ++k) demanded.update(flat(true, 0, true, 1e6, 0));
  EXPECT_TRUE(demanded.holding());
}

TEST(HoldingBrake, MovingOnceAtRestIsARollBackUntilTractionIsAskedFor) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  h.update(flat(true, 0.12, false, 0, 0));  // held while still rolling to a stop: no roll-back
  h.update(flat(true, 0.05, false, 0, 0));
  EXPECT_FALSE(h.rollback());
  h.update(flat(false, 0.0, false, 0, 0));  // at rest
  h.update(flat(false, 0.02, false, 0, 0)); // below 0.1 km/h: still at rest
  EXPECT_FALSE(h.rollback());
  h.update(flat(false, 0.05, false, 0, 0)); // 0.18 km/h: rolling
  EXPECT_TRUE(h.rollback());
  EXPECT_TRUE(h.holding());
  h.update(flat(false, 0.0, false, 0, 0));
  EXPECT_TRUE(h.rollback());          // latched
  h.update(flat(false, 0.0, true, 0, 0));
  EXPECT_FALSE(h.rollback());         // the driver acts
}

// The reference speed of a train slowing through 0.1 km/h scatters about it
// (0.003 m/s a sample): a reading below it and the next above is the noise of
// a train still slowing, not one moving again. Taken as at rest below
// 0.1 km/h, 14 of the paper envelope's nominal stops were reported as rolling
// back and braked at full service, none having moved backwards.
TEST(HoldingBrake, ATrainSlowingThroughTheRollBackSpeedIsNotRollingBack) {
  bc::HoldingBrake h(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);  // roll-back above 0.1 km/h (0.028 m/s)
  for (const double speed : {0.030, 0.027, 0.0285, 0.026, 0.029, 0.020, 0.016, 0.012}) {
    h.update(flat(true, speed, false, 0, 0));
    EXPECT_FALSE(h.rollback()) << speed;
  }
  // Come to rest below half that speed, the train that moves again is rolling back.
  h.update(flat(true, 0.0, false, 0, 0));
  h.update(flat(true, 0.02, false, 0, 0));
  EXPECT_FALSE(h.rollback());
  h.update(flat(true, 0.03, false, 0, 0));
  EXPECT_TRUE(h.rollback());
}

TEST(HoldingBrake, ItsPressureIsSentAtRestOrOnTheHoldWhereTheBrakeAppliedCouldNotHoldTheTrain) {
  // Held at 0.4 km/h slowing at 0.2 m/s^2, rest is 0.56 s on. On the flat
  // the friction brake holds the train at rest: the pressure is due then.
  const double rest_s = 0.4 / 3.6 / 0.2;
  EXPECT_NEAR(due_after_s(0.4 / 3.6, 0.2, 0.2), rest_s, 0.015);
  // A train that creeps without slowing is held by when it would have come to rest ...
  bc::HoldingBrake creeping(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  int k = 0;
  for (; k < 1000 && !creeping.pressure_due(); ++k) creeping.update(flat(true, 0.1, false, 0, 0, 0.1));
  EXPECT_NEAR(k * kDt, 0.1 / 0.1, 0.015);
  // ... and a released demand, or a lost speed, sends it at once.
  bc::HoldingBrake released(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  released.update(flat(true, 0.12, false, 0, 0, 0.2));
  EXPECT_FALSE(released.pressure_due());
  released.update(flat(false, 0.11, false, 0, 0, 0.2));
  EXPECT_TRUE(released.pressure_due());
  bc::HoldingBrake blind(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  blind.update(flat(true, 0.12, false, 0, 0, 0.2));
  blind.without_speed();
  EXPECT_TRUE(blind.pressure_due());
  // Uphill the gradient does part of the braking. At rest the friction brake
  // applied must hold the train against the gradient's pull, what the train
  // slows at beyond it, with a fifth to spare; the holding pressure makes up
  // what it lacks. The friction brake 0.12 of 0.2, 0.6 of it: it holds the
  // train, and the pressure is due at rest.
  EXPECT_NEAR(due_after_s(0.4 / 3.6, 0.2, 0.12), rest_s, 0.015);
  // 0.11, 0.55 of it: short of 0.6, but a fifth over the pull of 0.09 it
  // lacks nothing; due a dead time before rest, to arrive at rest.
  EXPECT_NEAR(due_after_s(0.4 / 3.6, 0.2, 0.11), rest_s - kDeadTimeS, 0.015);
  // 0.08: it lacks 1.2 * 0.12 - 0.08 = 0.064 of 0.58 the holding pressure adds;
  // due a dead time and twice the lag that takes to fill (0.12 s) before rest.
  EXPECT_NEAR(due_after_s(0.4 / 3.6, 0.2, 0.08), rest_s - kDeadTimeS - 2 * kTauS * -std::log(1 - 0.064 / 0.58), 0.015);
  // 0.1 of 0.3 from 0.43 km/h: rest is 0.4 s on, less than the fill takes: due on the hold.
  EXPECT_EQ(due_after_s(0.12, 0.3, 0.1), 0.0);
  // Never without a hold.
  bc::HoldingBrake moving(bc::HoldingConfig{}, kDt, kDeadTimeS, kTauS);
  moving.update(flat(true, 2.0, false, 0, 0, 0.2));
  moving.without_speed();
  EXPECT_FALSE(moving.pressure_due());
}
