// The supervision's state machines on their own: deceleration shortfall and
// excess, a bogie that does not follow, a load reading the loop contradicts.
#include <gtest/gtest.h>

#include <cmath>

#include "brake/control/supervision.hpp"

namespace bc = brake::control;

namespace {

constexpr double kDt = 0.01;

// Periods of `seconds`.
int periods(double seconds) { return static_cast<int>(std::lround(seconds / kDt)); }

}  // namespace

TEST(DecelSupervision, AShortfallIsRaisedWhenTheMeanOverItsTimeIsBeyondTheMarginAndClearsAfterAsLongWithin) {
  const bc::SupervisionConfig c;  // 0.15 m/s^2 on average over 2 s
  bc::DecelSupervision s(c, kDt);
  for (int k = 0; k < periods(1.9); ++k) s.update(true, true, true, 1.0, 0.8);
  EXPECT_FALSE(s.shortfall());
  for (int k = 0; k < periods(0.2); ++k) s.update(true, true, true, 1.0, 0.8);
  EXPECT_TRUE(s.shortfall());
  EXPECT_FALSE(s.excess());
  EXPECT_NEAR(s.error_mps2(), -0.2, 1e-12);
  // Not watched (a slide, the last metres): what was found holds.
  for (int k = 0; k < periods(5); ++k) s.update(true, false, false, 1.0, 1.0);
  EXPECT_TRUE(s.shortfall());
  // Back to 0.05 short: the mean is within the margin after 0.7 s, and has
  // been for the supervision's time 1.9 s later.
  for (int k = 0; k < periods(2.5); ++k) s.update(true, true, true, 1.0, 0.95);
  EXPECT_TRUE(s.shortfall());
  for (int k = 0; k < periods(0.2); ++k) s.update(true, true, true, 1.0, 0.95);
  EXPECT_FALSE(s.shortfall());
  // Release clears everything, the window too.
  for (int k = 0; k < periods(2.1); ++k) s.update(true, true, true, 1.0, 1.2);
  EXPECT_TRUE(s.excess());
  s.update(false, false, false, 0, 0);
  EXPECT_FALSE(s.excess());
  for (int k = 0; k < periods(1.9); ++k) s.update(true, true, true, 1.0, 1.2);
  EXPECT_FALSE(s.excess());
}

// The measured deceleration of phonic wheels scatters by some 0.05 m/s^2: a
// train 0.2 short that reads within the margin every fourth period is short
// all the same (judged period by period, it would never be reported).
TEST(DecelSupervision, AShortfallWhoseReadingsDipIntoTheMarginNowAndThenIsReported) {
  bc::DecelSupervision s(bc::SupervisionConfig{}, kDt);
  for (int k = 0; k < periods(2.1); ++k) s.update(true, true, true, 1.0, k % 4 == 3 ? 0.95 : 0.75);
  EXPECT_TRUE(s.shortfall());
  EXPECT_NEAR(s.error_mps2(), -0.2, 1e-9);
}

// A second of 0.25 too much in a window otherwise on target is 0.125 over the
// window: no excess. 0.2 too much for the whole window is one.
TEST(DecelSupervision, ATransientBeyondTheMarginIsJudgedByWhatItDoesToTheWindow) {
  bc::DecelSupervision s(bc::SupervisionConfig{}, kDt);
  for (int k = 0; k < periods(1); ++k) s.update(true, true, true, 1.0, 1.0);
  for (int k = 0; k < periods(1); ++k) s.update(true, true, true, 1.0, 1.25);
  for (int k = 0; k < periods(1); ++k) s.update(true, true, true, 1.0, 1.0);
  EXPECT_FALSE(s.excess());
  EXPECT_NEAR(s.error_mps2(), 0.125, 1e-9);
  for (int k = 0; k < periods(2.1); ++k) s.update(true, true, true, 1.0, 1.2);
  EXPECT_TRUE(s.excess());
}

// A window shorter than twenty periods moves one period at a time: it is as long as configured.
TEST(DecelSupervision, AWindowOfAFewPeriodsIsAsLongAsConfigured) {
  bc::SupervisionConfig c;
  c.decel_time_s = 0.05;
  bc::DecelSupervision s(c, kDt);
  for (int k = 0; k < 4; ++k) s.update(true, true, true, 1.0, 0.8);
  EXPECT_FALSE(s.shortfall());
  s.update(true, true, true, 1.0, 0.8);
  EXPECT_TRUE(s.shortfall());
}

// A stop's length goes with the deceleration's fraction: 0.12 short of a
// quarter of full service is a stop 1.9 times as long, and reported, where
// 0.12 short of full service is within the margin. Below, the margin keeps
// what the measurement and an unknown gradient of 5 per mille take.
TEST(DecelSupervision, TheMarginIsAFractionOfTheTargetWithinItsBounds) {
  const bc::SupervisionConfig c;  // a fifth, 0.05 to 0.15 m/s^2
  EXPECT_DOUBLE_EQ(c.decel_margin_at(1.1), 0.15);
  EXPECT_DOUBLE_EQ(c.decel_margin_at(0.5), 0.1);
  EXPECT_DOUBLE_EQ(c.decel_margin_at(0.1), 0.05);
  const auto shortfall_of = [&](double target, double measured) {
    bc::DecelSupervision s(c, kDt);
    for (int k = 0; k < periods(2.1); ++k) s.update(true, true, true, target, measured);
    return s.shortfall();
  };
  EXPECT_TRUE(shortfall_of(0.25, 0.13));
  EXPECT_FALSE(shortfall_of(1.0, 0.88));
  EXPECT_FALSE(shortfall_of(0.25, 0.21));
}

// decel and pi over-brake by design in their delay: an excess is judged on a
// window wholly after it. Short in the delay is short all the same.
TEST(DecelSupervision, AnExcessIsJudgedOnlyOverAWindowWhollyWatchedForItAShortfallFromTheBuildUp) {
  bc::DecelSupervision over(bc::SupervisionConfig{}, kDt), under(bc::SupervisionConfig{}, kDt);
  for (int k = 0; k < periods(2.1); ++k) {
    over.update(true, true, false, 1.0, 1.3);
    under.update(true, true, false, 1.0, 0.7);
  }
  EXPECT_FALSE(over.excess());
  EXPECT_TRUE(under.shortfall());
  // Watched for it from now: half the window is the delay's.
  for (int k = 0; k < periods(1); ++k) over.update(true, true, true, 1.0, 1.3);
  EXPECT_FALSE(over.excess());
  for (int k = 0; k < periods(1.1); ++k) over.update(true, true, true, 1.0, 1.3);
  EXPECT_TRUE(over.excess());
}

namespace {

// A bogie that works: its pressure follows the target 0.3 s late with a 0.45 s
// lag (the bench's valves), within the hold band and with transducer noise.
struct Cylinder {
  double lag_s = 0.45;
  double pressure = 0;
  std::array<double, 30> delay{};
  std::size_t head = 0;
  double step(double target, int k) {
    const double delayed = delay[head];
    delay[head] = target;
    head = (head + 1) % delay.size();
    pressure += (delayed - pressure) * (1 - std::exp(-kDt / lag_s));
    return pressure + 1.5e3 * std::sin(0.7 * k) + 8e3;  // noise, and 8 kPa held off in the hold band
  }
};

struct Bogies {
  bc::BogieSupervision s{bc::SupervisionConfig{}, kDt};
  std::array<double, bc::kMaxBogies> target{}, measured{};
  std::bitset<bc::kMaxBogies> have = std::bitset<bc::kMaxBogies>().set(), dumping, wsp, backup;
  bool emergency = false;
  void update(bool braking = true) { s.update(braking, emergency, 4, target, measured, have, dumping, wsp, backup); }
};

// An emergency's step to target_pa: the bench's bogie unit, 1.2 times slower
// (the fleet's scatter is 0.2), fills its pilot towards the reservoir
// (900 kPa, 1 s) and the cylinder follows it; bogie 2 is cut out. When each
// was failed (-1: never), and how far the first trailed its model.
struct EmergencyStep {
  double failed_at = -1, cut_out_failed_at = -1, worst_trail = 0;
};

EmergencyStep emergency_step(double target_pa, bool emergency) {
  constexpr double kSlow = 1.2;
  Bogies b;
  b.emergency = emergency;
  Cylinder cylinder{.lag_s = 0.45 * kSlow};
  double pilot = 0;
  EmergencyStep r;
  for (int k = 0; k < periods(6); ++k) {
    const double t = k * kDt;
    if (pilot < target_pa) pilot = std::min(target_pa, pilot + (900e3 - pilot) * (1 - std::exp(-kDt / (1.0 * kSlow))));
    b.target.fill(target_pa);
    b.measured.fill(cylinder.step(pilot, k));
    b.measured[1] = 0;  // cut out
    b.update();
    r.worst_trail = std::max(r.worst_trail, b.s.expected_pa(0) - b.measured[0]);
    if (r.failed_at < 0 && b.s.failed()[0]) r.failed_at = t;  // failed is held until release
    if (r.cut_out_failed_at < 0 && b.s.failed()[1]) r.cut_out_failed_at = t;
  }
  return r;
}

}  // namespace

// Through WSP cycling the reference speed is a rolling axle's only between
// dumps, and even then that axle creeps behind the train; in a dump it is
// carried on at its limit. A train decelerating at 0.5 m/s^2 against a
// target of 1.0: every second the axles creep 0.4 m/s behind it over 0.3 s
// (still tracked), then the reference falls at its 2 m/s^2 limit for 0.3 s
// (not tracked), and snaps back to an axle regaining the train's speed from
// 0.6 m/s below (tracked, rising). What is taken is the train's 0.5, within
// the 0.05 the reference's tolerance allows; its derivative would say
// anything from -2 to 2. Known nine periods in ten.
TEST(SlidingDeceleration, ThroughWspCyclingItIsTheTrainsDecelerationNotTheCreepNorTheDumps) {
  bc::SlidingDeceleration d;
  double train = 30, reference = train, worst = 0;
  int known = 0, judged = 0;
  for (int k = 0; k < periods(20); ++k) {
    const double t = k * kDt, phase = std::fmod(t, 1.0);
    train -= 0.5 * kDt;
    bool tracking = true;
    if (phase < 0.3) {
      reference = train;  // rolling
    } else if (phase < 0.6) {
      reference = train - 0.4 * (phase - 0.3) / 0.3;  // creeping away, tracked
    } else if (phase < 0.9) {
      reference -= 2.0 * kDt;  // carried on at its limit through the dump
      tracking = false;
    } else {
      reference = train - 0.6 * (1.0 - phase) / 0.1;  // regaining the train's speed
    }
    d.update(true, tracking, reference, 1.0, kDt);
    if (t >= 3) {
      ++judged;
      if (d.known()) {
        ++known;
        worst = std::max(worst, std::abs(d.decel_mps2() - 0.5));
      }
    }
  }
  EXPECT_GT(known, 0.9 * judged);
  EXPECT_LT(worst, 0.05);
}

// A slide of every axle: the reference falls at its limit towards a wheel
// 5 m/s below the train, meets it as the wheel spins up again, and tracks it
// for 0.2 s while it rises; the train meanwhile brakes at 0.9 as asked.
// Taken, that wheel would read as a train braking at -1.4 m/s^2. Not known
// at first, nor after release.
TEST(SlidingDeceleration, AWheelSpinningUpFromADeepSlideIsNotTheTrain) {
  bc::SlidingDeceleration d;
  EXPECT_FALSE(d.known());
  double train = 30, reference = train, lowest = 10;
  for (int k = 0; k < periods(12); ++k) {
    const double t = k * kDt;
    train -= 0.9 * kDt;
    bool tracking = true;
    if (t < 3 || t >= 6.5) {
      reference = train;
    } else if (t < 6) {
      reference = std::max(reference - 2.0 * kDt, train - 5.0 + (t - 3) * 0.1);
      tracking = false;
    } else if (t < 6.2) {
      reference += 1.0 * kDt;  // the wheel regaining speed, tracked
    } else {
      reference += (train - reference) * 0.2;  // catching up at the reference's rate, not tracked
      tracking = false;
    }
    d.update(true, tracking, reference, 0.9, kDt);
    if (d.known()) lowest = std::min(lowest, d.decel_mps2());
  }
  EXPECT_NEAR(lowest, 0.9, 0.05);
  d.update(false, true, 0, 0, kDt);
  EXPECT_FALSE(d.known());
}

TEST(BogieSupervision, ABogieThatFollowsThroughAStepAndARampIsNeverFailed) {
  Bogies b;
  Cylinder cylinder;
  for (int k = 0; k < periods(20); ++k) {
    // A full-service step, then an ATO-like ramp down and up.
    const double t = k * kDt;
    const double target = t < 8 ? 450e3 : 450e3 - 150e3 * std::sin(0.5 * (t - 8));
    b.target.fill(target);
    b.measured.fill(cylinder.step(target, k));
    b.update();
    ASSERT_FALSE(b.s.failed().any()) << "at " << t << " s";
  }
}

// An emergency step: the bench's bogie unit fills its pilot towards the
// reservoir (900 kPa, 1 s) and the cylinder follows it 0.3 s later through
// 0.45 s, here 1.2 times slower than that (the fleet's scatter is 0.2). Its
// pressure trails the model's by more than 120 kPa, but closes on it: no
// fault. (Judged by the distance alone it was failed after 1.12 s, as 145 of
// 300 healthy fleet trains had a bogie failed in emergency.) A cut-out bogie
// on the same step does not close, and is failed within a second.
TEST(BogieSupervision, ASlowFillThatClosesOnTheModelIsNoFaultACutOutOnTheSameStepIs) {
  const auto r = emergency_step(470e3, false);
  EXPECT_LT(r.failed_at, 0);
  EXPECT_GT(r.worst_trail, 120e3);  // far beyond the 50 kPa band
  EXPECT_GT(r.cut_out_failed_at, 0);
  EXPECT_LT(r.cut_out_failed_at, 1.0);
}

// The same step to 580 kPa, where a train's emergency needs nearly the
// largest pressure: near the reservoir the pilot fills slower still, and the
// reading falls behind the model by more than the model closes. In emergency
// a reading that rises towards its target at 50 kPa/s or more is following;
// out of it, one that rises as fast as a relay valve three times slower than
// the model would from there, as this one does. A cut-out bogie on the same
// step is failed all the same.
TEST(BogieSupervision, AnEmergencyFillNearTheReservoirIsFollowingACutOutOnItIsNot) {
  for (const bool emergency : {true, false}) {
    const auto r = emergency_step(580e3, emergency);
    EXPECT_LT(r.failed_at, 0) << emergency;
    EXPECT_GT(r.cut_out_failed_at, 0) << emergency;
    EXPECT_LT(r.cut_out_failed_at, 1.0) << emergency;
  }
}

// A service ramp of 200 kPa/s from 60 to 420 kPa (ED handing over to EP at
// low speed). Bogie 0's relay valve is 2.5 times slower than the bench's: it
// trails the model by up to 88 kPa, beyond the band, all along the ramp, and
// is following (judged by its distance to the model alone, it was failed as
// the ramp ended). Bogie 1 is as slow and leaks: it stops rising 100 kPa short
// of the target, and is failed once it has stood there for the time. Bogie 2
// is five times slower, slower than the slowest valve still working: it is
// failed as the ramp ends, as it was by the distance alone.
TEST(BogieSupervision, AValveSlowerThanTheModelFollowsARampOneThatStopsShortOrIsSlowerStillIsFailed) {
  Bogies b;
  Cylinder slow{.lag_s = 2.5 * 0.45}, leaking{.lag_s = 2.5 * 0.45}, slowest{.lag_s = 5 * 0.45}, bench;
  double worst_trail = 0, short_since = -1, leak_failed_at = -1, slowest_failed_at = -1;
  for (int k = 0; k < periods(10); ++k) {
    const double t = k * kDt;
    const double target = std::min(420e3, 60e3 + 200e3 * t);
    b.target.fill(target);
    b.measured = {slow.step(target, k), std::min(leaking.step(target, k), 320e3), slowest.step(target, k),
                  bench.step(target, k)};
    b.update();
    worst_trail = std::max(worst_trail, b.s.expected_pa(0) - b.measured[0]);
    if (short_since < 0 && b.measured[1] >= 320e3) short_since = t;
    if (leak_failed_at < 0 && b.s.failed()[1]) leak_failed_at = t;
    if (slowest_failed_at < 0 && b.s.failed()[2]) slowest_failed_at = t;
    ASSERT_FALSE(b.s.failed()[0]) << t;
    ASSERT_FALSE(b.s.failed()[3]) << t;
  }
  EXPECT_GT(worst_trail, 80e3);  // beyond the 50 kPa band
  EXPECT_GT(leak_failed_at, short_since + 1.0);
  EXPECT_LT(leak_failed_at, short_since + 3.0);
  EXPECT_GT(slowest_failed_at, 0);
  EXPECT_LT(slowest_failed_at, 2.5);
}

TEST(BogieSupervision, ACutOutALeakAndABackupAreFailedWsPDumpsAreNot) {
  Bogies b;
  Cylinder cylinders[4];
  bool raised_late = false;
  double cut_out_failed_at = -1;
  for (int k = 0; k < periods(10); ++k) {
    const double t = k * kDt;
    b.target.fill(400e3);
    for (std::size_t i = 0; i < 4; ++i) b.measured[i] = cylinders[i].step(400e3, k);
    b.measured[1] = 0;                                          // cut out: never fills
    if (t > 5) b.measured[2] = std::min(b.measured[2], 320e3);  // a leak from 5 s: 80 kPa short
    b.wsp[3] = t > 4 && t < 7;                                  // WSP dumps bogie 4 for 3 s
    if (b.wsp[3]) b.measured[3] = 50e3;
    b.update();
    if (t < 0.5) {
      EXPECT_FALSE(b.s.failed()[1]) << t;  // 400 kPa off, eight bands: 1.5 s / 7, after its dead time and lag
    }
    if (t > 6.6 && !b.s.failed()[2]) raised_late = true;        // 1.5 s after the leak's onset (1.6 bands: the full time)
    if (cut_out_failed_at < 0 && b.s.failed()[1]) cut_out_failed_at = t;
  }
  EXPECT_TRUE(b.s.failed()[1]);
  EXPECT_LT(cut_out_failed_at, 1.0);  // far off: sooner than the time
  EXPECT_TRUE(b.s.failed()[2]);
  EXPECT_FALSE(raised_late);
  EXPECT_FALSE(b.s.failed()[3]);
  EXPECT_FALSE(b.s.failed()[0]);
  // A bogie unit on its local backup has lost our targets: failed after the
  // time, not for a late target or two.
  b.backup[0] = true;
  for (int k = 0; k < 3; ++k) b.update();
  EXPECT_FALSE(b.s.failed()[0]);
  for (int k = 0; k < periods(1.5); ++k) b.update();
  EXPECT_TRUE(b.s.failed()[0]);
  // Until the next release.
  b.backup.reset();
  b.update(false);
  EXPECT_FALSE(b.s.failed().any());
}

TEST(BogieSupervision, AReadingBackAfterLongerThanTheDeadTimeRestartsTheModelAShorterGapDoesNot) {
  Bogies b;
  Cylinder followed, cut_out;
  double cut_out_failed_at = -1;
  for (int k = 0; k < periods(6); ++k) {
    const double t = k * kDt;
    // Bogie 1 follows 400 kPa, but for 1 s from 1 s this unit neither reads it
    // nor knows its target (its bus is down; what it last knew was 100 kPa).
    const bool deaf = t >= 1 && t < 2;
    b.have[0] = !deaf;
    b.target[0] = t < 2 ? 100e3 : 400e3;
    b.measured[0] = followed.step(t < 1 ? 100e3 : 400e3, k);
    // Bogie 2 is cut out, and its reading drops out for two periods in every twenty.
    b.have[1] = k % 20 >= 2;
    b.target[1] = 400e3;
    b.measured[1] = cut_out.step(0, k);
    b.update();
    ASSERT_FALSE(b.s.failed()[0]) << "at " << t << " s";
    if (cut_out_failed_at < 0 && b.s.failed()[1]) cut_out_failed_at = t;
  }
  EXPECT_GT(cut_out_failed_at, 0);
  EXPECT_LT(cut_out_failed_at, 1.0) << "short gaps keep the model: far off, sooner than the time";
}

// A WSP dump empties the cylinder by a third in 0.1 s. A reading that does
// not fall in two dumps is not the cylinder's; one such dump, or dumps whose
// reading falls, fail nothing; nor does a dump from below 30 kPa.
TEST(BogieSupervision, AReadingThatDoesNotFallInTwoDumpsIsFailed) {
  Bogies b;
  b.target = {60e3, 300e3, 300e3, 20e3};
  b.measured[0] = 39e3;  // stuck: its cylinder is at the reservoir's pressure
  b.measured[3] = 20e3;  // too low to judge a dump by
  for (std::size_t i = 0; i < 4; ++i) b.s.start_from(i, b.target[i]);  // braking for a while
  double cylinder = 300e3;
  for (int k = 0; k < periods(4); ++k) {
    const double t = k * kDt;
    const bool dump = std::fmod(t, 1.0) >= 0.5 && std::fmod(t, 1.0) < 0.65;  // 0.15 s at 0.5 s and 1.5 s
    b.dumping = dump ? std::bitset<bc::kMaxBogies>().set() : std::bitset<bc::kMaxBogies>();
    b.wsp = b.dumping;
    cylinder = dump ? cylinder * std::exp(-kDt / 0.25) : 300e3;
    b.measured[1] = cylinder;
    b.measured[2] = t < 1 ? 300e3 : cylinder;  // stuck in the first dump only
    b.update();
    if (t < 1.5) {
      EXPECT_FALSE(b.s.failed()[0]) << t;
    }
  }
  EXPECT_TRUE(b.s.failed()[0]);
  EXPECT_FALSE(b.s.failed()[1]);
  EXPECT_FALSE(b.s.failed()[2]);
  EXPECT_FALSE(b.s.failed()[3]);
  b.update(false);
  EXPECT_FALSE(b.s.failed().any());
}

// A transducer stuck at 230 kPa, the target rising to 250 kPa: the model
// closes on the reading, but the reading was beyond the target all the way,
// which no filling cylinder is. It is failed before the model reaches the
// band around it (once credited as closing, it never was).
TEST(BogieSupervision, AReadingBeyondItsTargetIsNoCylinderClosingOnItsModel) {
  Bogies b;
  double failed_at = -1;
  for (int k = 0; k < periods(3); ++k) {
    const double t = k * kDt;
    b.target.fill(std::min(250e3, 250e3 * t));  // the rate limit's ramp
    b.measured.fill(230e3);
    b.update();
    if (failed_at < 0 && b.s.failed()[0]) failed_at = t;
  }
  ASSERT_GT(failed_at, 0);
  EXPECT_LT(failed_at, 0.8);
}

// What a bogie delivers, for the estimates: the model's pressure, except
// where its reading is ahead of the model on the way to the target and was
// seen moving there (a cylinder faster than the model): then the reading,
// no further than the target. A reading behind the model has not arrived;
// a transducer stuck between the model and the target never moved.
TEST(BogieSupervision, ACylinderAheadOfItsModelDeliversItsReadingALateOrStuckOneTheModel) {
  Bogies b;
  Cylinder fast{.lag_s = 0.1}, slow{.lag_s = 1.5};
  double reading_at_half_s = 0, model_at_half_s = 0, delivered_at_half_s = 0, largest_step = 0, last = 0;
  b.measured = {0, 0, 200e3, 0};  // released, bogie 2's transducer already stuck
  for (int k = 0; k < periods(1); ++k) b.update(false);
  for (int k = 0; k < periods(4); ++k) {
    b.target.fill(400e3);
    b.measured = {fast.step(400e3, k), slow.step(400e3, k), 200e3, 0};
    b.update();
    const double delivered = b.s.delivered_pa(0);
    EXPECT_GE(delivered, b.s.expected_pa(0)) << k;
    EXPECT_LE(delivered, 400e3) << k;
    largest_step = std::max(largest_step, std::abs(delivered - last));
    last = delivered;
    if (k == periods(0.5)) {
      reading_at_half_s = b.measured[0];
      model_at_half_s = b.s.expected_pa(0);
      delivered_at_half_s = delivered;
    }
    EXPECT_EQ(b.s.delivered_pa(1), b.s.expected_pa(1)) << k;
    EXPECT_EQ(b.s.delivered_pa(2), b.s.expected_pa(2)) << k;
  }
  EXPECT_DOUBLE_EQ(delivered_at_half_s, reading_at_half_s);
  EXPECT_GT(reading_at_half_s, model_at_half_s + 200e3);
  EXPECT_DOUBLE_EQ(last, b.s.expected_pa(0));  // arrived: the model again
  EXPECT_LT(largest_step, 50e3);  // the fast reading moves up to 40 kPa in a period, the lead's band is 10
}

TEST(LoadPlausibility, ALoopNeedingMoreThanTheMarginMoreForceThanTheReadingSaysIsLatchedUntilStandstill) {
  const bc::SupervisionConfig c;  // 25 % for 3 s
  bc::LoadPlausibility p(c, kDt);
  for (int k = 0; k < periods(10); ++k) p.update(true, false, 1.2);
  EXPECT_FALSE(p.implausible());
  for (int k = 0; k < periods(2.9); ++k) p.update(true, false, 1.4);
  EXPECT_FALSE(p.implausible());
  for (int k = 0; k < periods(0.2); ++k) p.update(true, false, 1.4);
  EXPECT_TRUE(p.implausible());
  EXPECT_DOUBLE_EQ(p.worst_ratio(), 1.4);
  // Lighter than read (or stronger pads) is the safe direction: not this fault. Latched meanwhile.
  for (int k = 0; k < periods(10); ++k) p.update(true, false, 0.6);
  EXPECT_TRUE(p.implausible());
  p.update(false, true, 1.0);
  EXPECT_FALSE(p.implausible());
}
