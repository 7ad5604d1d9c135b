#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "brake/runtime/alloc_counter.hpp"
#include "brake/control/brake_force.hpp"
#include "brake/control/controller.hpp"

namespace bc = brake::control;

namespace {

// A point-mass train inside the test: cylinder pressure follows the target
// with a first-order lag, force by Eq. (3) with the *true* friction, no
// resistance. Enough to check the closed loop without the plant.
struct PointMassLoop {
  bc::Config config = bc::paper_test_train();
  double true_friction_motor = 0.34;
  double true_friction_trailer = 0.36;
  double speed = 22.2;  // 80 km/h
  double decel = 0;
  double time = 0;
  std::array<double, bc::kMaxBogies> pressure{};
  bc::CommandInput command{.demand = bc::Demand::service, .service_level = 1.0, .ato_target_mps2 = 0,
                           .emergency_traction = false, .valid = true};
  bool sliding = false;
  double slip_mps = 0;  // every axle this much slower than the train

  double mass_equivalent() const {
    double m = 0;
    for (std::size_t c = 0; c < config.train.car_count; ++c) {
      const auto& car = config.train.cars[c];
      m += (car.tare_mass_kg + car.aw3_payload_kg) * (1 + car.rotating_mass_factor);
    }
    return m;
  }

  bc::Inputs inputs() const {
    bc::Inputs in;
    in.command = command;
    for (std::size_t b = 0; b < config.train.bogie_count(); ++b) {
      auto& bogie = in.bogies[b];
      bogie.axle_speed_mps = {speed - slip_mps, speed - slip_mps};
      bogie.sliding = {sliding, false};
      bogie.cylinder_pressure_pa = pressure[b];
      bogie.load_pressure_pa = config.train.load.air_spring_aw3_pa;
      bogie.speed_valid = bogie.pressure_valid = bogie.load_valid = true;
    }
    for (std::size_t c = 0; c < config.train.car_count; ++c) in.ed[c] = {0, 0, false, true};  // pure pneumatic
    return in;
  }

  void advance(const bc::Outputs& out) {
    const double dt = config.control.period_s;
    const auto& e = config.train.brake;
    double force = 0;
    for (std::size_t b = 0; b < config.train.bogie_count(); ++b) {
      pressure[b] += (out.target_pressure_pa[b] - pressure[b]) * (1 - std::exp(-dt / 0.3));
      const double f = config.train.cars[b / 2].motor ? true_friction_motor : true_friction_trailer;
      force += e.cylinders_per_bogie * std::max(0.0, pressure[b] * e.cylinder_area_m2 - e.spring_force_n) *
               e.brake_ratio * e.efficiency * f;
    }
    decel = speed > 0 ? force / mass_equivalent() : 0;
    speed = std::max(0.0, speed - decel * dt);
    time += dt;
  }
};

struct Trace {
  double mean_error = 0;  // actual - target, from 8 s after initiation while above 20 km/h
};

Trace run(PointMassLoop& loop, bc::Mode mode) {
  loop.config.control.mode = mode;
  bc::Controller controller(loop.config);
  double sum = 0;
  int n = 0;
  while (loop.speed > 20 / 3.6) {
    const auto& out = controller.step(loop.inputs());
    loop.advance(out);
    if (loop.time >= 8) {
      sum += loop.decel - out.status.target_decel_mps2;
      ++n;
    }
  }
  EXPECT_GT(n, 100);
  return {sum / n};
}

// Brakes the loop until `until_s`; returns the beta_hat_final applied then.
double brake_until(PointMassLoop& loop, bc::Controller& controller, double until_s) {
  while (loop.time < until_s) loop.advance(controller.step(loop.inputs()));
  return controller.outputs().status.beta_hat_final;
}

}  // namespace

TEST(Controller, WithoutDisturbanceBothModesCommandTheSamePressures) {
  PointMassLoop a, b;
  a.config.control.mode = bc::Mode::nominal;
  b.config.control.mode = bc::Mode::decel;
  bc::Controller nominal(a.config), decel(b.config);
  while (a.speed > 20 / 3.6) {
    const auto& oa = nominal.step(a.inputs());
    const auto& ob = decel.step(b.inputs());
    for (std::size_t i = 0; i < 4; ++i) ASSERT_NEAR(oa.target_pressure_pa[i], ob.target_pressure_pa[i], 1.0) << a.time;
    EXPECT_LT(std::abs(ob.status.beta_hat), 0.01);
    a.advance(oa);
    b.advance(ob);
  }
  EXPECT_NEAR(a.decel, 1.175, 0.01);
}

TEST(Controller, Friction05DecelConvergesToTargetNominalDoesNot) {
  PointMassLoop nominal, decel;
  for (auto* loop : {&nominal, &decel}) loop->true_friction_motor = loop->true_friction_trailer = 0.5;
  const auto n = run(nominal, bc::Mode::nominal);
  const auto d = run(decel, bc::Mode::decel);
  // Nominal: too much force by the friction ratio (0.5 / 0.35 => about +0.45 m/s^2).
  EXPECT_GT(n.mean_error, 0.35);
  // Decel: within the dead zone (c0 = 0.05) scaled by the friction ratio.
  EXPECT_LT(std::abs(d.mean_error), 0.05 * 0.5 / 0.34);
}

TEST(Controller, PiModeAlsoConvergesOnFriction05) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  const auto p = run(loop, bc::Mode::pi);
  EXPECT_LT(std::abs(p.mean_error), 0.08);
}

TEST(Controller, NoBrakeCommandMeansNoBetaAndNoPressure) {
  PointMassLoop loop;
  loop.command = {.demand = bc::Demand::release, .service_level = 0, .ato_target_mps2 = 0,
                  .emergency_traction = false, .valid = true};
  bc::Controller controller(loop.config);
  for (int k = 0; k < 600; ++k) {
    const auto& out = controller.step(loop.inputs());
    EXPECT_EQ(out.status.beta_hat, 0.0);
    EXPECT_EQ(out.status.beta_hat_final, 0.0);
    EXPECT_FALSE(out.status.brake_active);
    for (double p : out.target_pressure_pa) EXPECT_EQ(p, 0.0);
    loop.advance(out);
  }
}

// Uphill, a pneumatic train decelerates by 0.35 m/s^2 of gradient alone and
// is asked for 0.2: each mode's correction takes the force to 0. The cylinders
// then wait at the return spring's pressure, where they give no force, rather
// than toggle between it and 0 (valve wear); a release empties them.
TEST(Controller, ABrakeAskedWithNoForceNeededHoldsTheCylindersAtTheSpringsPressure) {
  for (auto mode : {bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive}) {
    PointMassLoop loop;
    loop.config.control.mode = mode;
    loop.command = {.demand = bc::Demand::ato, .service_level = 0, .ato_target_mps2 = 0.2,
                    .emergency_traction = false, .valid = true};
    const double spring_pa = bc::spring_pressure_pa(loop.config.train.brake);
    bc::Controller controller(loop.config);
    bc::Outputs out;
    int at_spring = 0, periods = 0;
    while (loop.time < 20) {
      out = controller.step(loop.inputs());
      loop.advance(out);
      loop.speed -= 0.35 * loop.config.control.period_s;
      if (loop.time < 10) continue;
      ++periods;
      if (out.status.target_force_n > 0) continue;
      ++at_spring;
      for (std::size_t b = 0; b < loop.config.train.bogie_count(); ++b)
        EXPECT_DOUBLE_EQ(out.target_pressure_pa[b], spring_pa) << static_cast<int>(mode);
    }
    EXPECT_GT(at_spring, periods / 2) << static_cast<int>(mode);
    loop.command.demand = bc::Demand::release;
    while (loop.time < 22) {
      out = controller.step(loop.inputs());
      loop.advance(out);
    }
    for (double p : out.target_pressure_pa) EXPECT_EQ(p, 0.0) << static_cast<int>(mode);
  }
}

TEST(Controller, EmergencyIgnoresBetaAndAppliesTheNominalEmergencyForceAtOnce) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  loop.command.demand = bc::Demand::emergency;
  bc::Controller controller(loop.config);
  const auto& first = controller.step(loop.inputs());
  const auto& e = loop.config.train.brake;
  const auto& trailer = loop.config.train.cars[1];
  const double bogie_force = 0.5 * (trailer.tare_mass_kg + trailer.aw3_payload_kg) * 1.2 *
                             (loop.mass_equivalent() / (loop.config.train.cars[0].tare_mass_kg +
                                                        loop.config.train.cars[0].aw3_payload_kg +
                                                        trailer.tare_mass_kg + trailer.aw3_payload_kg));
  const double expected = (bogie_force / (e.cylinders_per_bogie * e.brake_ratio * e.efficiency * 0.36) +
                           e.spring_force_n) / e.cylinder_area_m2;
  EXPECT_NEAR(first.target_pressure_pa[2], expected, 1.0);  // no jerk or rate limit in emergency
  EXPECT_TRUE(first.emergency);
  for (int k = 0; k < 1000; ++k) {
    const auto& out = controller.step(loop.inputs());
    ASSERT_EQ(out.status.beta_hat, 0.0);
    ASSERT_EQ(out.status.beta_hat_final, 0.0);
    loop.advance(out);
  }
}

TEST(Controller, BetaIsAppliedOnlyFromTheDelayOn) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  bool estimated_before_delay = false;
  while (loop.time < 6) {
    const auto& out = controller.step(loop.inputs());
    if (loop.time < 4.0 - 1e-9) {
      ASSERT_EQ(out.status.beta_hat_final, 0.0) << loop.time;
      estimated_before_delay |= out.status.beta_hat > 0.1;
    }
    loop.advance(out);
  }
  EXPECT_TRUE(estimated_before_delay);  // the estimator runs from brake initiation
  EXPECT_GT(controller.outputs().status.beta_hat_final, 0.2);
}

TEST(Controller, WhileSlidingBetaMayRiseOrHoldButNeverFall) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  const double before = brake_until(loop, controller, 7);
  ASSERT_GT(before, 0.2);
  // An axle slides and the train brakes less than nominal: beta_hat falls...
  loop.sliding = true;
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;
  double lowest_hat = before;
  while (loop.time < 10) {
    const auto& out = controller.step(loop.inputs());
    lowest_hat = std::min(lowest_hat, out.status.beta_hat);
    ASSERT_GE(out.status.beta_hat_final, before) << loop.time;  // ...but the applied value does not
    loop.advance(out);
  }
  EXPECT_LT(lowest_hat, before - 0.2);
  // When the slide ends, the estimate is applied again.
  loop.sliding = false;
  while (loop.time < 13) loop.advance(controller.step(loop.inputs()));
  EXPECT_LT(controller.outputs().status.beta_hat_final, before - 0.1);
}

TEST(Controller, TheAppliedBetaFollowsItsStepsAtTheConfiguredRate) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  const double per_period = loop.config.control.beta_rate_mps3 * loop.config.control.period_s;
  double last = 0, largest_step = 0;
  while (loop.time < 9) {
    const auto& out = controller.step(loop.inputs());
    largest_step = std::max(largest_step, std::abs(out.status.beta_hat_final - last));
    last = out.status.beta_hat_final;
    loop.advance(out);
  }
  EXPECT_LE(largest_step, per_period + 1e-12);
  EXPECT_GT(last, 0.2);  // and still gets there: 0.4 m/s^2 takes 1.6 s at 0.25 m/s^3
}

// The estimate swings with WSP dump cycles; by default it holds through a
// slide, and only the paper's literal rule lets it rise.
TEST(Controller, WhileSlidingBetaHoldsByDefaultAndRisesOnlyUnderThePapersLiteralRule) {
  for (auto rule : {bc::SlideRule::hold, bc::SlideRule::rise_or_hold}) {
    PointMassLoop loop;
    loop.config.control.slide_rule = rule;
    loop.true_friction_motor = loop.true_friction_trailer = 0.45;
    bc::Controller controller(loop.config);
    const double before = brake_until(loop, controller, 7);
    ASSERT_GT(before, 0.1);
    loop.sliding = true;
    loop.true_friction_motor = loop.true_friction_trailer = 0.6;  // the estimate rises during the slide
    double highest = before;
    while (loop.time < 11) {
      loop.advance(controller.step(loop.inputs()));
      highest = std::max(highest, controller.outputs().status.beta_hat_final);
    }
    if (rule == bc::SlideRule::hold) EXPECT_DOUBLE_EQ(highest, before);
    else EXPECT_GT(highest, before + 0.1);
  }
}

// The loop's cylinders follow their target at once through 0.3 s, ahead of
// the model's 0.3 s dead time and 0.5 s lag. Weak pads (0.25 for 0.35) need
// more force, and the correction gives more from when it is on, most of it
// within 1.5 s. (Counting the cylinders at the model's pressure, their early
// force read as a strong train: the correction took 0.30 m/s^2 away at
// 0.8 s, and gave under half of what the pads need by 2 s.)
TEST(Controller, AdaptiveGivesWeakPadsMoreForceFromTheStartWhereTheCylindersLeadTheirModel) {
  PointMassLoop loop;
  loop.config.control.mode = bc::Mode::adaptive;
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;
  bc::Controller controller(loop.config);
  double least = 0;
  while (loop.time < 1.5) least = std::min(least, -brake_until(loop, controller, loop.time + 0.01));
  const double at_1_5_s = -controller.outputs().status.beta_hat_final;
  const double needed = -brake_until(loop, controller, 6);
  EXPECT_GT(least, -1e-3);  // never less force than nominal
  EXPECT_GT(needed, 0.3);
  EXPECT_GT(at_1_5_s, 0.8 * needed);
}

// A wet patch early in the stop: no added force while an axle slides, and
// no more than then for a while after; as the axles hold, the bound rises
// and the correction goes on to what weak pads need.
TEST(Controller, AfterASlideTheAdaptiveCorrectionRecoversToTheForceWeakPadsNeed) {
  PointMassLoop loop;
  loop.config.control.mode = bc::Mode::adaptive;
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;
  bc::Controller controller(loop.config);
  constexpr double kSlideFromS = 1.0, kSlideToS = 2.0;
  const double at_slide = -brake_until(loop, controller, kSlideFromS);  // the correction, more force positive
  ASSERT_GT(at_slide, 0.05) << "on, and still short of what the pads need";
  loop.sliding = true;
  while (loop.time < kSlideToS) loop.advance(controller.step(loop.inputs()));
  loop.sliding = false;
  // slide_hold_s (1 s) and then the bound's rise: no more than it allows.
  const double rise = loop.config.control.adaptive_slide_recovery_mps3;
  while (loop.time < kSlideToS + 2.5) {
    const auto& out = controller.step(loop.inputs());
    ASSERT_LE(-out.status.beta_hat_final, at_slide + rise * (loop.time - kSlideToS) + 0.02) << loop.time;
    loop.advance(out);
  }
  while (loop.time < 12) loop.advance(controller.step(loop.inputs()));
  const auto& s = controller.outputs().status;
  EXPECT_GT(-s.beta_hat_final, at_slide + 0.1);
  EXPECT_NEAR(loop.decel, s.target_decel_mps2, 0.05) << "the weak train brakes at its target again";
}

// Before a slide is flagged every axle creeps, faster than the train but
// within the reference speed's limits: that reads as a train braking too
// hard, and the correction takes force away. At the flag it goes back to
// what it was before the creep, and takes no more away after the slide
// until the rail has carried the brake for a while.
TEST(Controller, AtASlideTheAdaptiveCorrectionGoesBackToBeforeTheAxlesCrept) {
  PointMassLoop loop;
  loop.config.control.mode = bc::Mode::adaptive;
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;
  bc::Controller controller(loop.config);
  // The creep starts at 6 s and the slide is flagged at 6.5 s: "before" is
  // the correction a creep lookback before the flag (more force positive).
  const double before_creep = -brake_until(loop, controller, 6.5 - loop.config.control.adaptive_creep_lookback_s);
  ASSERT_GT(before_creep, 0.05) << "on, and adding force for the weak pads";
  brake_until(loop, controller, 6);
  double lowest_in_creep = before_creep;
  while (loop.time < 6.5) {
    loop.slip_mps += 0.8 * loop.config.control.period_s;  // the axles 0.8 m/s^2 faster than the train
    loop.advance(controller.step(loop.inputs()));
    lowest_in_creep = std::min(lowest_in_creep, -controller.outputs().status.beta_hat_final);
  }
  ASSERT_LT(lowest_in_creep, before_creep - 0.1) << "the creep read as a train braking too hard";
  loop.sliding = true;
  const double rate = loop.config.control.adaptive_rate_mps3;
  while (loop.time < 7) {
    const auto& out = controller.step(loop.inputs());
    const bool back = loop.time > 6.5 + (before_creep - lowest_in_creep) / rate + 0.02;  // at the correction's rate
    if (back) {
      ASSERT_GE(-out.status.beta_hat_final, before_creep - 0.02) << loop.time;
    }
    loop.advance(out);
  }
  // The axles roll again, then creep once more without a slide being
  // flagged: until no axle has slid for adaptive_creep_release_s, the
  // correction takes no more force away.
  loop.sliding = false;
  loop.slip_mps = 0;
  const double released_s = 7 + loop.config.control.adaptive_creep_release_s;
  while (loop.time < released_s) {
    const bool creeps = loop.time >= 8.5 && loop.time < 9;
    loop.slip_mps = creeps ? loop.slip_mps + 0.8 * loop.config.control.period_s : 0.0;
    const auto& out = controller.step(loop.inputs());
    ASSERT_GE(-out.status.beta_hat_final, before_creep - 0.02) << loop.time;
    loop.advance(out);
  }
  while (loop.time < 14) loop.advance(controller.step(loop.inputs()));
  EXPECT_NEAR(loop.decel, controller.outputs().status.target_decel_mps2, 0.05) << "the weak train brakes at its target";
}

// The cylinders act a dead time after what is sent: in the adaptive mode EP
// is sent the target's jerk-limited ramp that far ahead, so that the
// pressures it sends at t are those the mode without the lead sends at
// t + adaptive_ep_lead_s. None into a slide, and none once a lost feedback
// has degraded the mode to nominal.
TEST(Controller, TheAdaptiveModeSendsEpTheTargetsRampADeadTimeAhead) {
  enum class Case { rolling, sliding, degraded };
  for (const auto c : {Case::rolling, Case::sliding, Case::degraded}) {
    PointMassLoop loop;
    loop.config.control.mode = bc::Mode::adaptive;
    loop.config.control.adaptive_min_delay_s = 1.0;  // the correction stays off: both send the nominal build-up
    loop.sliding = c == Case::sliding;
    auto without = loop.config;
    without.control.adaptive_ep_lead_s = 0;
    bc::Controller ahead(loop.config), plain(without);
    const double period_s = loop.config.control.period_s;
    const auto shift = static_cast<std::size_t>(std::lround(loop.config.control.adaptive_ep_lead_s / period_s));
    ASSERT_GT(shift, 0u);
    std::vector<std::array<double, bc::kMaxBogies>> sent_ahead, sent_plain;
    bool degraded = false;
    while (loop.time < loop.config.control.adaptive_min_delay_s - 0.05) {
      auto in = loop.inputs();
      if (c == Case::degraded) in.bogies[1].pressure_valid = false;
      sent_ahead.push_back(ahead.step(in).target_pressure_pa);
      degraded = ahead.outputs().status.degraded;
      sent_plain.push_back(plain.step(in).target_pressure_pa);
      loop.advance(plain.outputs());
    }
    ASSERT_EQ(degraded, c == Case::degraded);
    // Compared from once the pressure rate limit has let the lead's first
    // step through (or, degraded, has taken it away again).
    const std::size_t later = c == Case::rolling ? shift : 0;
    const std::size_t from =
        c == Case::degraded ? static_cast<std::size_t>(std::lround((loop.config.control.ride_through_s + 0.1) / period_s))
                            : shift / 2;
    ASSERT_LT(from + later + 10, sent_plain.size());
    for (std::size_t i = from; i + later < sent_plain.size(); ++i) {
      for (std::size_t b = 0; b < loop.config.train.bogie_count(); ++b) {
        ASSERT_NEAR(sent_ahead[i][b], sent_plain[i + later][b], 100.0) << static_cast<int>(c) << ", period " << i;
      }
    }
    if (c == Case::rolling) {
      EXPECT_GT(sent_ahead[from][0], sent_plain[from][0] + 10e3);
    }
  }
}

// An axle far below the reference slides before its WSP unit flags it.
TEST(Controller, AnAxleWellBelowTheReferenceCountsAsSlidingWithoutItsFlag) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  const double before = brake_until(loop, controller, 7);
  ASSERT_GT(before, 0.2);
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;  // beta_hat falls...
  const double slide_end_s = 7 + 0.9 * loop.config.control.slide_confirm_s;
  while (loop.time < slide_end_s + loop.config.control.slide_hold_s - 0.02) {
    auto in = loop.inputs();
    if (loop.time < slide_end_s) in.bogies[3].axle_speed_mps[1] = loop.speed - 1.5;  // ...but an unflagged axle is 1.5 m/s slow
    const auto& out = controller.step(in);
    ASSERT_GE(out.status.beta_hat_final, before) << loop.time;
    loop.advance(out);
  }
}

// A wheel of another diameter than the calibration knows (beyond its wear
// limits), or a sensor reading low, keeps its axle below the reference with
// no WSP flag for the whole brake: once that has lasted slide_confirm_s it
// is no slide, and the correction and the supervision act again.
TEST(Controller, AnAxleThatStaysBelowTheReferenceUnflaggedIsNoSlide) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  const double before = brake_until(loop, controller, 7);
  loop.true_friction_motor = loop.true_friction_trailer = 0.25;
  double error_seen = 0;
  while (loop.time < 12) {
    auto in = loop.inputs();
    in.bogies[3].axle_speed_mps[1] = loop.speed - 1.5;
    const auto& out = controller.step(in);
    error_seen = std::min(error_seen, out.status.decel_error_mps2);
    loop.advance(out);
  }
  // The pads lost half their friction: the correction adds force well beyond the dead zone...
  EXPECT_LT(controller.outputs().status.beta_hat_final, before - 2 * loop.config.control.dead_zone_mps2);
  // ...and the supervision judged the shortfall on the way (it holds its last judgement through a slide).
  EXPECT_LT(error_seen, -0.1);
}

// At low speed a phonic wheel's window may hold no edge, and its reading dips
// for a period. Such dips, one axle after another every few periods, are no
// slide: the correction acts as without them.
TEST(Controller, AReadingThatDipsForAPeriodAtATimeIsNoSlide) {
  const auto final_after_weakening = [](bool dips) {
    PointMassLoop loop;
    loop.true_friction_motor = loop.true_friction_trailer = 0.5;
    bc::Controller controller(loop.config);
    brake_until(loop, controller, 7);
    loop.true_friction_motor = loop.true_friction_trailer = 0.25;
    for (int period = 0; loop.time < 12; ++period) {
      auto in = loop.inputs();
      if (dips && period % 4 == 0) in.bogies[(period / 4) % 4].axle_speed_mps[period % 8 / 4] = loop.speed - 1.5;
      loop.advance(controller.step(in));
    }
    return controller.outputs().status.beta_hat_final;
  };
  EXPECT_NEAR(final_after_weakening(true), final_after_weakening(false), 0.01);
}

// On rail that cannot carry the brake one bogie's WSP cycles for the whole
// stop. Another bogie whose cylinder stops filling (cut out) is failed all
// the same, and its force goes to the others; the dumping bogie is not
// failed. Judged by the train's slides, no bogie was judged while any slid.
TEST(Controller, ABogieCutOutWhileAnotherBogiesWspCyclesIsFailed) {
  PointMassLoop loop;
  // How this loop's cylinders follow: a period late, through 0.3 s.
  loop.config.supervision.cylinder_dead_time_s = loop.config.control.period_s;
  loop.config.supervision.cylinder_tau_s = 0.3;
  bc::Controller controller(loop.config);
  brake_until(loop, controller, 2);
  std::uint16_t failed_at_4s = 0;
  while (loop.time < 8) {
    // Bogie 4 dumps for 0.3 s of every second: the flags never stay clear for slide_hold_s.
    const bool dumping = std::fmod(loop.time, 1.0) < 0.3;
    auto in = loop.inputs();
    in.bogies[3].sliding = {dumping, false};
    const auto& out = controller.step(in);
    loop.advance(out);
    loop.pressure[1] = 0;  // bogie 2: cut out
    if (dumping) loop.pressure[3] *= 0.9;
    if (loop.time < 4) failed_at_4s = out.status.failed_bogies;
  }
  EXPECT_EQ(failed_at_4s, 1u << 1) << "failed within 2 s of the cut-out";
  EXPECT_EQ(controller.outputs().status.failed_bogies, 1u << 1);
  EXPECT_TRUE(controller.outputs().status.faults.bogie_fault);
}

TEST(Controller, DeadZoneHoldsSmallChangesButNotTheirAccumulation) {
  PointMassLoop loop;
  loop.config.control.beta_rate_mps3 = 0;  // the paper's steps, as they come out of the dead zone
  bc::Controller controller(loop.config);
  while (loop.time < 5) loop.advance(controller.step(loop.inputs()));
  const double c0 = loop.config.control.dead_zone_mps2;
  double last_final = controller.outputs().status.beta_hat_final;
  double last_hat = controller.outputs().status.beta_hat;
  int jumps = 0;
  // Friction drifts up slowly: beta_hat moves far less than c0 per cycle.
  while (loop.time < 12) {
    loop.true_friction_motor += 0.0001;
    loop.true_friction_trailer += 0.0001;
    const auto& out = controller.step(loop.inputs());
    ASSERT_LT(std::abs(out.status.beta_hat - last_hat), c0 / 10);
    if (std::abs(out.status.beta_hat - last_final) > c0) {
      ASSERT_EQ(out.status.beta_hat_final, out.status.beta_hat);
      ++jumps;
    } else {
      ASSERT_EQ(out.status.beta_hat_final, last_final);
    }
    last_final = out.status.beta_hat_final;
    last_hat = out.status.beta_hat;
    loop.advance(out);
  }
  EXPECT_GE(jumps, 2);  // small steps accumulated past c0, more than once
}

TEST(Controller, StaleCommandBrakesAtFullService) {
  PointMassLoop loop;
  loop.command = {.demand = bc::Demand::release, .service_level = 0, .ato_target_mps2 = 0,
                  .emergency_traction = false, .valid = false};
  bc::Controller controller(loop.config);
  while (loop.time < 5) loop.advance(controller.step(loop.inputs()));
  const auto& s = controller.outputs().status;
  EXPECT_TRUE(s.faults.command_stale);
  EXPECT_TRUE(s.brake_active);
  EXPECT_NEAR(s.target_decel_mps2, 1.175, 1e-3);
  EXPECT_NEAR(loop.decel, 1.175, 0.05);
}

TEST(Controller, StalePressureFeedbackLongerThanARideThroughDropsDecelToNominal) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  while (loop.time < 8) loop.advance(controller.step(loop.inputs()));
  const double held = controller.outputs().status.beta_hat_final;
  ASSERT_GT(held, 0.2);
  auto in = loop.inputs();
  in.bogies[1].pressure_valid = false;
  // The first period without it is a late frame: reported, the correction held.
  const auto& first = controller.step(in);
  EXPECT_TRUE(first.status.faults.pressure_stale);
  EXPECT_FALSE(first.status.degraded);
  EXPECT_EQ(first.status.beta_hat_final, held);
  // Past ride_through_s (0.5 s) it is a loss: nominal.
  for (int k = 0; k < 50; ++k) controller.step(in);
  const auto& out = controller.outputs();
  EXPECT_TRUE(out.status.degraded);
  EXPECT_EQ(out.status.mode, bc::Mode::nominal);
  EXPECT_TRUE(out.status.faults.pressure_stale);
  EXPECT_EQ(out.status.beta_hat_final, 0.0);
}

TEST(Controller, ALateFrameIsRiddenThroughButALongLossRestartsTheEstimator) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.5;
  bc::Controller controller(loop.config);
  const double held = brake_until(loop, controller, 8);
  ASSERT_GT(held, 0.2);
  // Targets of the last period with every input, to compare the gap's with.
  auto targets = controller.outputs().target_pressure_pa;
  double largest_move_pa = 0;
  auto stale = [&](int periods) {
    for (int k = 0; k < periods; ++k) {
      auto in = loop.inputs();
      in.bogies[2].speed_valid = false;
      loop.advance(controller.step(in));
      if (k < 40) {  // well inside ride_through_s (0.5 s)
        EXPECT_EQ(controller.outputs().status.mode, bc::Mode::decel);
        for (std::size_t b = 0; b < 4; ++b) {
          largest_move_pa = std::max(largest_move_pa, std::abs(controller.outputs().target_pressure_pa[b] - targets[b]));
          targets[b] = controller.outputs().target_pressure_pa[b];
        }
      }
    }
    loop.advance(controller.step(loop.inputs()));
  };
  stale(3);  // 30 ms: a late frame, ridden through with the correction held
  EXPECT_EQ(controller.outputs().status.mode, bc::Mode::decel);
  EXPECT_NEAR(controller.outputs().status.beta_hat_final, held, loop.config.control.dead_zone_mps2);
  // Dropping to nominal would have moved every target by the rate limit (15 kPa a period); held, they barely move.
  EXPECT_LT(largest_move_pa, 3e3);
  stale(60);  // 0.6 s: longer than ride_through_s, the estimate and its delay start again
  EXPECT_EQ(controller.outputs().status.beta_hat_final, 0.0);
  EXPECT_LT(std::abs(controller.outputs().status.beta_hat), 0.05);
}

TEST(Controller, NonFiniteInputsNeverReachAnOutput) {
  PointMassLoop loop;
  bc::Controller controller(loop.config);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2000; ++k) {
    auto in = loop.inputs();
    in.bogies[k % 4].axle_speed_mps[0] = nan;
    in.bogies[(k + 1) % 4].cylinder_pressure_pa = inf;
    in.bogies[(k + 2) % 4].load_pressure_pa = nan;
    in.ed[0].achieved_n = nan;
    in.command.ato_target_mps2 = inf;
    const auto& out = controller.step(in);
    for (double p : out.target_pressure_pa) ASSERT_TRUE(std::isfinite(p) && p >= 0 && p <= 600e3);
    for (double f : out.ed_request_n) ASSERT_TRUE(std::isfinite(f) && f >= 0);
    ASSERT_TRUE(std::isfinite(out.status.beta_hat));
    loop.advance(out);
  }
}

TEST(Controller, OutputsStayWithinPhysicalLimits) {
  PointMassLoop loop;
  loop.true_friction_motor = loop.true_friction_trailer = 0.1;  // decel will ask for a lot
  bc::Controller controller(loop.config);
  while (loop.speed > 0) {
    const auto& out = controller.step(loop.inputs());
    for (double p : out.target_pressure_pa) ASSERT_LE(p, loop.config.train.max_cylinder_pressure_pa);
    ASSERT_LE(std::abs(out.status.beta_hat_final), loop.config.control.beta_limit_mps2);
    loop.advance(out);
  }
}

TEST(Controller, StepAllocatesNothingAndIsDeterministicInEveryMode) {
  for (const auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive}) {
    PointMassLoop a, b;
    a.true_friction_motor = b.true_friction_motor = 0.45;
    a.config.control.mode = b.config.control.mode = mode;
    bc::Controller ca(a.config), cb(b.config);
    const long before = brake::runtime::heap_allocations;
    for (int k = 0; k < 50000; ++k) {
      if (k % 1500 == 0) a.speed = b.speed = 22.2;  // keep braking from speed, through every phase
      const auto& oa = ca.step(a.inputs());
      const auto& ob = cb.step(b.inputs());
      ASSERT_EQ(std::memcmp(oa.target_pressure_pa.data(), ob.target_pressure_pa.data(), sizeof oa.target_pressure_pa),
                0);
      a.advance(oa);
      b.advance(ob);
    }
    EXPECT_EQ(brake::runtime::heap_allocations - before, 0) << bc::kModeNames[static_cast<std::size_t>(mode)];
  }
}

// Without a speed the train is not known to stand: a first period before any
// feedback must not put the holding brake on a train that may be running.
TEST(Controller, TheHoldingBrakeWaitsForASpeedAndHoldsOnlyBelowItsSpeed) {
  PointMassLoop loop;
  bc::Controller controller(loop.config);
  bc::Inputs blind;
  blind.command = loop.command;
  EXPECT_FALSE(controller.step(blind).status.holding_brake);
  EXPECT_FALSE(controller.step(loop.inputs()).status.holding_brake);  // 80 km/h
  while (loop.speed > 0) loop.advance(controller.step(loop.inputs()));
  for (int k = 0; k < 10; ++k) loop.advance(controller.step(loop.inputs()));
  const auto& held = controller.outputs();
  EXPECT_TRUE(held.status.holding_brake);
  // Released: every bogie keeps its holding pressure.
  loop.command.demand = bc::Demand::release;
  for (int k = 0; k < 200; ++k) loop.advance(controller.step(loop.inputs()));
  for (std::size_t b = 0; b < 4; ++b) EXPECT_GT(controller.outputs().target_pressure_pa[b], 150e3) << b;
  EXPECT_TRUE(controller.outputs().status.holding_brake);
}

// The adaptive mode's hand-over, on a blended ATO stop at 54 km/h where ED
// alone can give the demand. While ED has not achieved its request (a slow
// ramp), EP fills the gap, and that fill does not take ED's request away (or
// EP would keep the brake and the regeneration be lost); once ED is there,
// ED takes up the EP that releases more slowly than asked: the train brakes
// neither short while ED ramps nor long while EP releases.
TEST(Controller, AdaptiveBlendingFillsEdsRampWithEpWithoutGivingEpEdsShare) {
  PointMassLoop loop;
  loop.config.control.mode = bc::Mode::adaptive;
  loop.speed = 15;
  loop.command = {.demand = bc::Demand::ato, .service_level = 0, .ato_target_mps2 = 0.3, .emergency_traction = false,
                  .valid = true};
  bc::Controller controller(loop.config);
  const auto& t = loop.config.train;
  const double spring_pa = bc::spring_pressure_pa(t.brake);
  auto ep_force = [&] {
    double f = 0;
    for (std::size_t b = 0; b < t.bogie_count(); ++b)
      f += bc::bogie_force_n(t.brake, t.cars[b / 2].motor ? t.brake.preset_friction_motor : t.brake.preset_friction_trailer,
                             loop.pressure[b]);
    return f;
  };
  std::array<double, bc::kMaxCars> ed_achieved{};
  auto step = [&] {
    auto in = loop.inputs();
    for (std::size_t c = 0; c < t.car_count; ++c)
      if (t.cars[c].motor) in.ed[c] = {ed_achieved[c], t.ed_capability_per_motor_car(loop.speed), false, true};
    const auto& out = controller.step(in);
    double ed = 0;
    for (double f : ed_achieved) ed += f;
    loop.advance(out);
    loop.speed -= ed / loop.mass_equivalent() * loop.config.control.period_s;
    return out;
  };
  auto ed_request = [](const bc::Outputs& out) {
    double f = 0;
    for (double r : out.ed_request_n) f += r;
    return f;
  };
  // ED achieves nothing for 1.5 s: EP fills, ED's request stays the whole demand.
  bc::Outputs out;
  while (loop.time < 1.5) out = step();
  const double demand = out.status.target_force_n;
  EXPECT_GT(ep_force(), 0.8 * demand);
  EXPECT_GT(out.target_pressure_pa[0], spring_pa + 100e3);
  EXPECT_GT(ed_request(out), 0.95 * demand);
  // ED achieves its request from now on: EP releases, and ED does not add to what EP still gives.
  double worst_over = 0;
  while (loop.time < 5) {
    for (std::size_t c = 0; c < t.car_count; ++c) ed_achieved[c] = out.ed_request_n[c];
    out = step();
    worst_over = std::max(worst_over, ed_request(out) + ep_force() - out.status.target_force_n);
  }
  // Not nil: these point-mass cylinders release faster than the gateway's model of them.
  EXPECT_LT(worst_over, 0.25 * demand);
  EXPECT_LT(ep_force(), 0.05 * demand);
  EXPECT_GT(ed_request(out), 0.95 * out.status.target_force_n);
}

namespace {

// One period of the loop with ED braking it too: each traction unit follows
// its request with a first-order lag (adaptive_ed_lag_s). Returns ED's force.
double advance_with_ed(PointMassLoop& loop, const bc::Outputs& out, std::array<double, bc::kMaxCars>& ed_achieved) {
  const double dt = loop.config.control.period_s;
  const double lag_gain = 1 - std::exp(-dt / loop.config.control.adaptive_ed_lag_s);
  double ed = 0;
  for (std::size_t c = 0; c < loop.config.train.car_count; ++c) {
    ed_achieved[c] += (out.ed_request_n[c] - ed_achieved[c]) * lag_gain;
    ed += ed_achieved[c];
  }
  loop.advance(out);
  loop.speed -= ed / loop.mass_equivalent() * dt;
  return ed;
}

// The adaptive mode's hand-over against cylinders that are exactly the
// gateway's model of them (its dead time, then its lag) and a steep fade:
// 90 kN fading between 10 and 3 km/h, 51 kN/s at 1 m/s^2. EP is sent what ED
// will not give a dead time on plus the lag times its growth, ED its fade a
// lag ahead, and ED and EP together give the target force through the fade.
// EP sent a dead time and lag ahead instead, as a ramp would be, meets the
// fade's corners a lag early and late: 7.1 kN off (a lag alone would be
// 0.37 x 51 kN/s x 0.5 s = 9.4 kN).
TEST(Controller, AdaptiveHandOverMeetsAFadesCornersThroughTheCylindersDeadTimeAndLag) {
  PointMassLoop loop;
  auto& t = loop.config.train;
  loop.config.control.mode = bc::Mode::adaptive;
  t.full_service_decel = bc::Curve{{0, 1.0}, {30, 1.0}};
  t.ed_capability_per_motor_car = bc::Curve{{3 / 3.6, 0}, {10 / 3.6, 90e3}, {60 / 3.6, 90e3}};
  loop.speed = 30 / 3.6;
  bc::Controller controller(loop.config);
  const auto& s = loop.config.supervision;
  const double dt = loop.config.control.period_s;
  const auto dead = static_cast<std::size_t>(std::lround(s.cylinder_dead_time_s / dt));
  std::vector<std::array<double, bc::kMaxBogies>> sent(dead + 1);
  std::array<double, bc::kMaxCars> ed_achieved{};
  const double ed_gain = 1 - std::exp(-dt / loop.config.control.adaptive_ed_lag_s);
  double worst_n = 0;
  for (std::size_t k = 0; loop.speed > 1 / 3.6; ++k) {
    auto in = loop.inputs();
    for (std::size_t c = 0; c < t.car_count; ++c)
      if (t.cars[c].motor) in.ed[c] = {ed_achieved[c], t.ed_capability_per_motor_car(loop.speed), false, true};
    const auto& out = controller.step(in);
    sent[k % sent.size()] = out.target_pressure_pa;
    const auto& arriving = sent[(k + 1) % sent.size()];  // sent a dead time ago
    double force = 0;
    for (std::size_t b = 0; b < t.bogie_count(); ++b) {
      loop.pressure[b] += (arriving[b] - loop.pressure[b]) * (1 - std::exp(-dt / s.cylinder_tau_s));
      force += bc::bogie_force_n(t.brake, t.cars[b / 2].motor ? t.brake.preset_friction_motor : t.brake.preset_friction_trailer,
                                 loop.pressure[b]);
    }
    for (std::size_t c = 0; c < t.car_count; ++c) {
      ed_achieved[c] += (std::min(out.ed_request_n[c], t.ed_capability_per_motor_car(loop.speed)) - ed_achieved[c]) * ed_gain;
      force += ed_achieved[c];
    }
    loop.speed -= force / loop.mass_equivalent() * dt;
    loop.time += dt;
    if (loop.speed < 12 / 3.6) worst_n = std::max(worst_n, std::abs(force - out.status.target_force_n));
  }
  EXPECT_LT(worst_n, 2e3);  // 1.2 kN
}

// ED follows its request with a first-order lag (adaptive_ed_lag_s). Once the
// adaptive mode's correction is on, ED is sent the target's jerk-limited ramp
// ahead by that lag and meets the target in step. Decel's ED trails the 0.2 s
// ramp from 0.5 to 0.3 m/s^2 by 0.15 s x 1 m/s^3 x (1 - exp(-0.2 / 0.15)) = 0.11 m/s^2.
double worst_ed_lag_after_ato_step(bc::Mode mode) {
  PointMassLoop loop;
  loop.config.control.mode = mode;
  loop.speed = 15;
  loop.command = {.demand = bc::Demand::ato, .service_level = 0, .ato_target_mps2 = 0.5, .emergency_traction = false,
                  .valid = true};
  bc::Controller controller(loop.config);
  const auto& t = loop.config.train;
  std::array<double, bc::kMaxCars> ed_achieved{};
  double worst = 0;
  while (loop.time < 8) {
    if (loop.time >= 6) loop.command.ato_target_mps2 = 0.3;
    auto in = loop.inputs();
    for (std::size_t c = 0; c < t.car_count; ++c)
      if (t.cars[c].motor) in.ed[c] = {ed_achieved[c], t.ed_capability_per_motor_car(loop.speed), false, true};
    const auto& out = controller.step(in);
    const double ed = advance_with_ed(loop, out, ed_achieved);
    if (loop.time >= 6) worst = std::max(worst, std::abs(ed - out.status.target_force_n) / loop.mass_equivalent());
  }
  return worst;
}

}  // namespace

TEST(Controller, AdaptiveModeSendsEdTheTargetsRampAheadByItsLag) {
  EXPECT_NEAR(worst_ed_lag_after_ato_step(bc::Mode::decel), 0.11, 0.01);
  EXPECT_LT(worst_ed_lag_after_ato_step(bc::Mode::adaptive), 0.03);
}

// A traction unit's report of what it can give carries noise (3 kN here, white
// per period). Where the report limits ED, every mode takes it through the
// unit's response (adaptive_ed_lag_s): taken as it comes, it moved every
// bogie's target by 11.5 kPa rms from one period to the next, more than the
// bogie units' hold band (10 kPa to open, 3 to close) lets pass without valve
// actions; so, by 1.2-1.4 kPa. ED is still asked for all it can give on average.
TEST(Controller, NoiseOfTheReportedEdCapabilityDoesNotReachTheCylinderTargetsInAnyMode) {
  struct Result {
    double target_change_rms_kpa, ed_request_over_available;
  };
  auto run = [](bc::Mode mode, double noise_n) {
    PointMassLoop loop;
    loop.config.control.mode = mode;
    bc::Controller controller(loop.config);
    const auto& t = loop.config.train;
    std::mt19937 random(7);
    std::normal_distribution<double> noise(0.0, noise_n);
    std::array<double, bc::kMaxCars> ed_achieved{};
    std::array<double, bc::kMaxBogies> last{};
    double squares = 0, requested = 0, available = 0;
    int n = 0;
    while (loop.time < 6) {
      auto in = loop.inputs();
      const double unit_can_give = 0.5 * t.ed_capability_per_motor_car(loop.speed);
      double can_give = 0;
      for (std::size_t c = 0; c < t.car_count; ++c)
        if (t.cars[c].motor) {
          can_give += unit_can_give;
          in.ed[c] = {ed_achieved[c], unit_can_give + noise(random), false, true};
        }
      const auto& out = controller.step(in);
      advance_with_ed(loop, out, ed_achieved);
      for (std::size_t b = 0; b < t.bogie_count(); ++b) {
        if (loop.time >= 3) {
          const double change = out.target_pressure_pa[b] - last[b];
          squares += change * change;
          ++n;
        }
        last[b] = out.target_pressure_pa[b];
      }
      if (loop.time >= 3) {
        for (double r : out.ed_request_n) requested += r;
        available += can_give;
      }
    }
    return Result{std::sqrt(squares / n) / 1e3, requested / available};
  };
  for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive}) {
    const Result quiet = run(mode, 0), noisy = run(mode, 3e3);
    std::printf("mode %d: target change per period, rms: %.2f kPa, without the noise %.2f kPa; "
                "ED asked for %.3f of what it can give\n",
                static_cast<int>(mode), noisy.target_change_rms_kpa, quiet.target_change_rms_kpa,
                noisy.ed_request_over_available);
    EXPECT_LT(noisy.target_change_rms_kpa, quiet.target_change_rms_kpa + 1.5) << static_cast<int>(mode);
    EXPECT_NEAR(quiet.ed_request_over_available, 1.0, 0.01) << static_cast<int>(mode);
    EXPECT_NEAR(noisy.ed_request_over_available, 1.0, 0.01) << static_cast<int>(mode);
  }
}

// Pads that warm through the stop (0.35 to 0.45 over 20 s) make a train that
// grows stronger all along: each move of the held estimate to less force is
// followed by another. Taken as a trend, the next move needs only the inner
// band, and the train brakes too hard by that band and the loop's lag
// (0.027 m/s^2); in steps of the dead zone it does by the dead zone and the
// lag (0.035). Once an axle has slid, the moves between slides are the
// wheels recovering, and the dead zone holds again (0.040).
TEST(Controller, AdaptiveFollowsATrainGrowingStrongerWithinTheInnerBandButNotAfterASlide) {
  for (const bool slid : {false, true}) {
    PointMassLoop loop;
    loop.speed = 140 / 3.6;
    loop.config.control.mode = bc::Mode::adaptive;
    bc::Controller controller(loop.config);
    if (slid) {
      brake_until(loop, controller, 4);
      loop.sliding = true;
      brake_until(loop, controller, 4.3);
      loop.sliding = false;
    }
    brake_until(loop, controller, 8);
    double most_over = 0;
    while (loop.time < 30) {
      loop.true_friction_motor = loop.true_friction_trailer = 0.35 + 0.1 * std::min(1.0, (loop.time - 8) / 20);
      const auto& out = controller.step(loop.inputs());
      loop.advance(out);
      if (loop.time > 9) most_over = std::max(most_over, loop.decel - out.status.target_decel_mps2);
    }
    ASSERT_GT(loop.speed, 5.0) << "still braking at the target's plateau";
    if (slid) EXPECT_GT(most_over, loop.config.control.adaptive_dead_zone_mps2);
    else EXPECT_LT(most_over, loop.config.control.adaptive_dead_zone_mps2);
  }
}
