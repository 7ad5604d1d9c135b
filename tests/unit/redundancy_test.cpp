// The hot-standby role machine: every transition, the priority rule, never
// two masters, no takeover on stale inputs, foreign masters.
#include "brake/gateway/redundancy.hpp"

#include <gtest/gtest.h>

namespace bg = brake::gateway;
using bg::Role;

namespace {

constexpr double kPeriod = 0.010;

bg::RedundancyConfig unit(std::uint8_t node, std::uint8_t priority) {
  bg::RedundancyConfig c;
  c.enabled = true;
  c.node = node;
  c.priority = priority;
  c.takeover_periods = 2;
  c.listen_s = 0.1;
  return c;
}

// Periods of one unit with what it hears from a partner that sends every
// period; a ready unit hears the train's frames after the partner's.
struct Bench {
  bg::Redundancy unit;
  double t = 0;
  explicit Bench(const bg::RedundancyConfig& c) : unit(c, kPeriod) {}
  // The partner's frames of this period, then this unit's step.
  Role period(Role partner, std::uint8_t partner_priority, bool ready = true, bool targets = false,
             bool partner_ready = true) {
    t += kPeriod;
    if (partner == Role::master || targets) unit.car_target_seen(t - 0.004);
    if (partner != Role::single)
      unit.supervision_seen(1 - unit.config().node, partner, partner_priority, partner_ready, t - 0.003);
    if (ready) unit.train_heard();
    return unit.step(t, ready);
  }
  Role quiet(bool ready = true) {
    t += kPeriod;
    if (ready) unit.train_heard();
    return unit.step(t, ready);
  }
  // Its own bus just went down: nothing heard, its inputs not yet stale.
  Role deaf() {
    t += kPeriod;
    return unit.step(t, true);
  }
};

}  // namespace

TEST(Redundancy, OffIsTodaysSingleGatewayThatAlwaysSends) {
  bg::Redundancy r({}, kPeriod);
  EXPECT_EQ(r.step(0.01, true), Role::single);
  EXPECT_TRUE(r.sends_targets());
  EXPECT_FALSE(r.foreign_master());
}

TEST(Redundancy, WithRedundancyOffAnyOtherGatewayIsAForeignMaster) {
  bg::Redundancy r({}, kPeriod);
  r.car_target_seen(0.005);
  r.step(0.01, true);
  EXPECT_TRUE(r.foreign_master());
  r.supervision_seen(1, Role::standby, 3, true, 0.015);
  r.step(0.02, true);
  EXPECT_EQ(r.foreign_count(), 2u);
  EXPECT_TRUE(r.sends_targets()) << "the fault is reported, the brake is not given away";
  // Latched for a second after the last one.
  for (double t = 0.03; t < 1.0; t += kPeriod) {
    r.step(t, true);
    ASSERT_TRUE(r.foreign_master()) << t;
  }
  r.step(1.03, true);
  EXPECT_FALSE(r.foreign_master());
}

TEST(Redundancy, AloneItListensThenBecomesMaster) {
  Bench b(unit(0, 2));
  int listening = 0;
  for (; b.quiet() == Role::listening && listening < 100; ++listening) EXPECT_FALSE(b.unit.sends_targets());
  EXPECT_NEAR(listening, 10, 1) << "the listen time of 0.1 s";
  EXPECT_EQ(b.unit.role(), Role::master);
  EXPECT_FALSE(b.unit.took_over()) << "nobody to take over from";
  EXPECT_TRUE(b.unit.sends_targets());
}

TEST(Redundancy, AMasterHeardWhileListeningMakesItStandby) {
  Bench b(unit(1, 1));
  EXPECT_EQ(b.period(Role::master, 2), Role::standby);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(b.period(Role::master, 2), Role::standby);
  EXPECT_FALSE(b.unit.sends_targets());
}

TEST(Redundancy, AMasterOfLowerPriorityIsNotPreemptedByAUnitThatComesBack) {
  // A failed master that comes back comes back as standby.
  Bench b(unit(0, 9));
  for (int i = 0; i < 30; ++i) EXPECT_EQ(b.period(Role::master, 1), Role::standby);
}

TEST(Redundancy, StartedTogetherTheHigherPriorityOneBecomesMaster) {
  bg::Redundancy a(unit(0, 1), kPeriod), c(unit(1, 5), kPeriod);
  int masters_at_once = 0;
  Role ra = Role::listening, rc = Role::listening;
  for (double t = 0.01; t < 0.5; t += kPeriod) {
    // Each hears what the other announced in its last period.
    a.supervision_seen(1, rc, 5, true, t - 0.005);
    c.supervision_seen(0, ra, 1, true, t - 0.003);
    if (rc == Role::master) a.car_target_seen(t - 0.006);
    if (ra == Role::master) c.car_target_seen(t - 0.004);
    ra = a.step(t, true);
    rc = c.step(t + 0.002, true);
    masters_at_once += ra == Role::master && rc == Role::master;
  }
  EXPECT_EQ(rc, Role::master);
  EXPECT_EQ(ra, Role::standby);
  EXPECT_EQ(masters_at_once, 0);
  EXPECT_FALSE(a.foreign_master());
  EXPECT_FALSE(c.foreign_master());
}

TEST(Redundancy, TheStandbyTakesOverWhenTheMastersFramesAreAbsentForTheTakeoverTime) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  // One period without the master is doubt, not a takeover.
  EXPECT_EQ(b.quiet(), Role::standby);
  // The second: its last frames are 23 ms old, more than 2 periods, so the
  // first CarTarget follows the master's last by 24 ms, inside the bogie
  // units' 25 ms.
  EXPECT_EQ(b.quiet(), Role::master);
  EXPECT_TRUE(b.unit.took_over());
  EXPECT_EQ(b.quiet(), Role::master);
  EXPECT_FALSE(b.unit.took_over()) << "once";
}

TEST(Redundancy, AStandbyWithStaleInputsNeverTakesOver) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(b.quiet(false), Role::standby) << i;
  // Inputs back, the master still gone: it listens for the takeover time
  // (2 periods) before it does, so that a live master would be heard first.
  EXPECT_EQ(b.quiet(true), Role::standby);
  EXPECT_EQ(b.quiet(true), Role::standby);
  EXPECT_EQ(b.quiet(true), Role::master);
}

TEST(Redundancy, AStandbyWhoseBusGoesDownDoesNotTakeTheSilenceForTheMastersFailure) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  // The master and the train fall silent together; for a takeover time
  // (and a period of doubt) the inputs still count as fresh.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(b.deaf(), Role::standby) << i;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(b.quiet(false), Role::standby) << i;
  // The same silence of the master with the train talking on is its failure.
  Bench c(unit(1, 1));
  for (int i = 0; i < 20; ++i) c.period(Role::master, 2);
  c.quiet();
  EXPECT_EQ(c.quiet(), Role::master);
}

TEST(Redundancy, AStandbyWhoseBusWasDownAndUpStaysStandbyWhenTheTrainIsHeardBeforeTheMaster) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  // Its bus down for half a second: nothing heard, not ready.
  for (int i = 0; i < 50; ++i) EXPECT_EQ(b.quiet(false), Role::standby) << i;
  // Up: the train's frames reach it a period before the master's.
  EXPECT_EQ(b.quiet(true), Role::standby) << "the master's silence is from before";
  for (int i = 0; i < 20; ++i) EXPECT_EQ(b.period(Role::master, 2), Role::standby) << i;
  EXPECT_FALSE(b.unit.foreign_master());
}

TEST(Redundancy, AMasterThatLostItsInputsHandsOverToAReadyStandby) {
  // The standby: the master still sends, but says it is not ready.
  Bench standby(unit(1, 1));
  for (int i = 0; i < 20; ++i) standby.period(Role::master, 2);
  // Twice the takeover time of hearing the train while the master says it cannot.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(standby.period(Role::master, 2, true, false, false), Role::standby) << i;
  EXPECT_EQ(standby.period(Role::master, 2, true, false, false), Role::master);
  EXPECT_TRUE(standby.unit.took_over());
  // A stall of the train: both lose their inputs, and the master says so
  // while this unit's inputs still look fresh. The train back, this unit
  // hears it a period before the master is ready again.
  Bench stall(unit(1, 1));
  for (int i = 0; i < 20; ++i) stall.period(Role::master, 2);
  for (int i = 0; i < 3; ++i) {
    stall.t += kPeriod;
    stall.unit.car_target_seen(stall.t - 0.004);
    stall.unit.supervision_seen(0, Role::master, 2, false, stall.t - 0.003);
    EXPECT_EQ(stall.unit.step(stall.t, true), Role::standby) << i;
  }
  EXPECT_EQ(stall.period(Role::master, 2, true, false, false), Role::standby);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(stall.period(Role::master, 2), Role::standby) << i;
  // Not when it is not ready itself.
  Bench stale(unit(1, 1));
  for (int i = 0; i < 20; ++i) stale.period(Role::master, 2);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(stale.period(Role::master, 2, false, false, false), Role::standby) << i;

  // The master of higher priority, without its inputs for the takeover time, yields to the claim.
  Bench master(unit(0, 2));
  while (master.quiet() != Role::master) {
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(master.period(Role::standby, 1, false), Role::master) << "no one else is";
  EXPECT_EQ(master.period(Role::master, 1, false), Role::standby);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(master.period(Role::master, 1), Role::standby) << i;
}

TEST(Redundancy, AMasterWhoseBusWasDownYieldsToTheMasterThatTookOverWhatEverItsPriority) {
  Bench b(unit(0, 9));
  while (b.quiet() != Role::master) {
  }
  for (int i = 0; i < 50; ++i) EXPECT_EQ(b.quiet(false), Role::master) << "alone on its bus: nothing to yield to";
  // Up again: the train first, the partner's claim two periods later.
  b.quiet(true);
  b.quiet(true);
  EXPECT_EQ(b.period(Role::master, 1), Role::standby);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(b.period(Role::master, 1), Role::standby) << i;
  // A master ready again for long enough is no longer displaced: the priority rule holds again.
  Bench c(unit(0, 9));
  while (c.quiet() != Role::master) {
  }
  for (int i = 0; i < 5; ++i) c.quiet(false);
  for (int i = 0; i < 10; ++i) c.quiet(true);
  EXPECT_EQ(c.period(Role::master, 1), Role::master);
}

TEST(Redundancy, AUnitWithStaleInputsAtStartUpWaitsAsStandby) {
  Bench b(unit(0, 2));
  for (int i = 0; i < 30; ++i) b.quiet(false);
  EXPECT_EQ(b.unit.role(), Role::standby);
  EXPECT_EQ(b.quiet(true), Role::standby);
  EXPECT_EQ(b.quiet(true), Role::standby);
  EXPECT_EQ(b.quiet(true), Role::master);
}

TEST(Redundancy, TwoMastersResolveByPriorityWithinOnePeriod) {
  // Both heard each other; then both claim at once.
  Bench low(unit(1, 1));
  while (low.period(Role::standby, 2, true, false, false) != Role::master) {
  }
  EXPECT_EQ(low.period(Role::master, 2), Role::standby);
  EXPECT_FALSE(low.unit.sends_targets());
  EXPECT_FALSE(low.unit.foreign_master()) << "a partner, not a foreign master";

  Bench high(unit(0, 2));
  while (high.quiet() != Role::master) {
  }
  for (int i = 0; i < 10; ++i) EXPECT_EQ(high.period(Role::master, 1), Role::master) << "the other one yields";
}

TEST(Redundancy, AClaimFromAPartnerBackFromAStallWaitsForItToYield) {
  // The master that took over hears the resumed one's claim, sent before
  // it froze: that one yields itself in its next period.
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  for (int i = 0; i < 3; ++i) b.quiet();
  ASSERT_EQ(b.unit.role(), Role::master);
  for (int i = 0; i < 100; ++i) b.quiet();  // the partner frozen for a second
  EXPECT_EQ(b.period(Role::master, 2), Role::master) << "a claim from before its stall";
  for (int i = 0; i < 10; ++i) EXPECT_EQ(b.period(Role::standby, 2), Role::master) << i;
  // A partner of higher priority that keeps claiming after its return wins.
  Bench c(unit(1, 1));
  for (int i = 0; i < 20; ++i) c.period(Role::master, 2);
  for (int i = 0; i < 103; ++i) c.quiet();
  EXPECT_EQ(c.period(Role::master, 2), Role::master);
  EXPECT_EQ(c.period(Role::master, 2), Role::master);
  EXPECT_EQ(c.period(Role::master, 2), Role::standby);
}

TEST(Redundancy, AMasterThatWasFrozenYieldsToTheMasterThatTookOverWhatEverItsPriority) {
  Bench b(unit(0, 9));
  while (b.quiet() != Role::master) {
  }
  // Frozen for 1 s; on resuming, its first period drains the partner's claims.
  b.t += 1.0;
  b.unit.supervision_seen(1, Role::master, 1, true, b.t + 0.005);
  b.unit.car_target_seen(b.t + 0.005);
  EXPECT_EQ(b.unit.step(b.t + kPeriod, true), Role::standby);
  b.t += kPeriod;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(b.period(Role::master, 1), Role::standby);
}

TEST(Redundancy, AStandbyWaitsForAHigherPriorityPartnerStillListening) {
  // Its own listen time ended first; the partner's is still running.
  Bench b(unit(1, 1));
  for (int i = 0; i < 30; ++i) EXPECT_NE(b.period(Role::listening, 4), Role::master) << i;
  // The partner does not become master (its inputs are stale): it says standby.
  EXPECT_EQ(b.period(Role::standby, 4, true, false, false), Role::master);
}

TEST(Redundancy, OfTwoReadyStandbysTheHigherPriorityOneBecomesMaster) {
  // Both waited as standby for the train (not ready at the end of their listen time).
  Bench low(unit(1, 1));
  for (int i = 0; i < 15; ++i) low.quiet(false);
  ASSERT_EQ(low.unit.role(), Role::standby);
  // Now both hear the train; the partner of priority 4 goes first.
  for (int i = 0; i < 2; ++i) EXPECT_EQ(low.period(Role::standby, 4), Role::standby) << i;
  EXPECT_EQ(low.period(Role::master, 4), Role::standby);
  // A ready partner that does not go after all: after three takeover times this one does.
  Bench wait(unit(1, 1));
  for (int i = 0; i < 15; ++i) wait.quiet(false);
  int periods = 0;
  while (wait.period(Role::standby, 4) == Role::standby && periods < 100) ++periods;
  EXPECT_NEAR(periods, 6, 1);
}

TEST(Redundancy, CarTargetsThatNoPartnerClaimsAreAForeignMaster) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  // The partner says standby, yet CarTargets keep coming: a spoofing node.
  for (int i = 0; i < 8; ++i) b.period(Role::standby, 2, true, true);
  EXPECT_TRUE(b.unit.foreign_master());
  EXPECT_GE(b.unit.foreign_count(), 1u);
  EXPECT_EQ(b.unit.role(), Role::standby) << "a master is on the bus: never a second";
}

TEST(Redundancy, AFrameWithThisUnitsOwnIdentityIsForeign) {
  Bench b(unit(0, 2));
  b.unit.supervision_seen(0, Role::master, 2, true, 0.001);
  b.unit.supervision_seen(5, Role::standby, 2, true, 0.002);
  b.quiet();
  EXPECT_TRUE(b.unit.foreign_master());
  EXPECT_EQ(b.unit.foreign_count(), 2u);
}

TEST(Redundancy, TheFirstTargetsOfANewMasterBeforeItsClaimAreNotForeign) {
  Bench b(unit(0, 2));
  while (b.quiet() != Role::master) {
  }
  b.unit.car_target_seen(b.t + 0.002);  // the partner's targets won arbitration over its supervision
  b.unit.supervision_seen(1, Role::master, 1, true, b.t + 0.004);
  b.quiet();
  b.quiet();
  b.quiet();
  EXPECT_FALSE(b.unit.foreign_master());
}

TEST(Redundancy, AMasterStoppedOnPurposeIsReplacedAtOnce) {
  Bench b(unit(1, 1));
  for (int i = 0; i < 20; ++i) b.period(Role::master, 2);
  b.unit.partner_offline();  // its last GatewayStatus: mode offline
  EXPECT_EQ(b.quiet(), Role::master);
  EXPECT_TRUE(b.unit.took_over());
}
