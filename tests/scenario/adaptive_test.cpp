// The adaptive mode against decel, the paper's method, on the paper's rows
// over noise seeds 1-8 (worst over seeds), and on the faults that once made
// it under-brake. Bounds are what the mode holds, with margin; the README
// says which of issue 11's goals it meets and which it does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "brake/config/gateway_config.hpp"
#include "brake/plant/lockstep.hpp"
#include "brake/proto/catalogue.hpp"
#include "campaign_report.hpp"
#include "matrix.hpp"
#include "paper_figures.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

struct Worst {
  double max_from_8s = 0, avg = 0, avg_jerk_limited = 0, max_after_buildup = 0;
};

bpl::Scenario seeded(std::string_view name, unsigned seed) {
  auto s = bpl::find_scenario(std::string(name), BRAKE_SOURCE_DIR "/plant/scenarios");
  s.seed = seed;
  return s;
}

// A scenario written out in the test, with its noise seed.
bpl::Scenario written(const std::string& text, unsigned seed) {
  auto s = bpl::parse_scenario(text, "test.toml");
  s.seed = seed;
  return s;
}

// How far the train falls short of its target and goes beyond it, the most,
// through the hand-over to EP: below this speed, until the holding brake.
struct OffTarget {
  double under = 0, over = 0;
};
OffTarget through_hand_over(const std::vector<bpl::TracePoint>& trace, double below_kmh) {
  OffTarget o;
  for (const auto& p : trace)
    if (p.speed_mps < below_kmh / 3.6 && p.speed_mps > 0.5 / 3.6) {
      o.under = std::max(o.under, p.target_decel_mps2 - p.decel_mps2);
      o.over = std::max(o.over, p.decel_mps2 - p.target_decel_mps2);
    }
  return o;
}

Worst worst_over_seeds(std::string_view name, bc::Mode mode) {
  Worst w;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto s = seeded(name, seed);
    const auto m = bpl::run_lockstep(s, mode, brake::config::GatewayConfig{}).metrics;
    EXPECT_TRUE(m.stopped) << name << " seed " << seed;
    w.max_from_8s = std::max(w.max_from_8s, std::abs(m.max_inst_decel_diff));
    w.avg = std::max(w.avg, std::abs(m.avg_decel_diff));
    w.avg_jerk_limited = std::max(w.avg_jerk_limited, std::abs(m.avg_decel_diff_jerk_limited));
    w.max_after_buildup = std::max(w.max_after_buildup, std::abs(m.max_inst_decel_diff_after_buildup));
  }
  return w;
}

}  // namespace

// From 8 s every Table 2 and 3 row within 0.06, issue 11's goal, each better
// than decel on its worst seed (decel: up to 0.148). The closest is
// ramp-varying (0.052): d's rate, a state of the estimator, follows its
// gradient's ramps; as a random walk alone d trailed them (0.066).
TEST(Adaptive, FromEightSecondsEveryPaperRowIsWithinHalfThePapersEnvelopeAndBetterThanDecel) {
  for (const auto& row : bpl::kPaperRows) {
    if (row.scenario.starts_with("antiskid") || row.scenario.starts_with("ato")) continue;
    const auto a = worst_over_seeds(row.scenario, bc::Mode::adaptive);
    const auto d = worst_over_seeds(row.scenario, bc::Mode::decel);
    std::printf("%-30s max from 8 s, after build-up, avg, avg jerk-limited: adaptive %.3f %.3f %.3f %.3f | "
                "decel %.3f %.3f %.3f %.3f\n",
                std::string(row.scenario).c_str(), a.max_from_8s, a.max_after_buildup, a.avg, a.avg_jerk_limited,
                d.max_from_8s, d.max_after_buildup, d.avg, d.avg_jerk_limited);
    EXPECT_LE(a.max_from_8s, 0.06) << row.scenario;
    EXPECT_LT(a.max_from_8s, d.max_from_8s) << row.scenario;
    // After the build-up within 0.10 too. The closest are ramp-varying
    // (0.099, 0.098 on seeds 9-24: the gradient changes faster than the
    // estimate and the cylinders follow) and friction-0.5 (0.095): pads of
    // 0.5 against 0.35 brake the build-up 1.4 times as hard as its model
    // says, and the train over-brakes until the correction reaches the
    // cylinders. The sooner the estimate knows k the less: weighed as a
    // fleet train's phonic wheels, not by the bench's quiet sensors, it
    // over-braked by 0.106.
    EXPECT_LE(a.max_after_buildup, 0.10) << row.scenario;
    // The average against the target as the paper steps it carries the
    // build-up's dead time and fill; against the jerk-limited target it is smaller still.
    EXPECT_LE(a.avg, 0.03) << row.scenario;
    EXPECT_LE(a.avg_jerk_limited, 0.03) << row.scenario;
  }
}

// Valve actions, summed per kind of test over seeds 1-5 as Table 4 counts
// them: within the paper's rate for every kind but the line ramp, where
// following a gradient that changes all the time moves the cylinders.
TEST(Adaptive, ValveActionsPerKindStayWithinThePapersRatesButOnTheLineRamp) {
  const auto scenarios = bpl::table4_groups(BRAKE_SOURCE_DIR "/plant/scenarios", 5);
  const auto rows = bpl::run_matrix(scenarios, brake::config::GatewayConfig{}, false);
  for (const auto& kind : bpl::valve_rates_by_kind(scenarios, rows)) {
    std::printf("%-32s adaptive %+.0f %%  decel %+.0f %%  paper %+.0f %%\n", std::string(kind.kind).c_str(),
                100 * kind.rate(kind.adaptive), 100 * kind.rate(), 100 * kind.paper_rate);
    EXPECT_LE(kind.rate(kind.adaptive), kind.kind == "line ramp" ? 1.3 : kind.paper_rate) << kind.kind;
  }
}

// On a poor rail the train slides throughout and the rail, not the
// cylinders, sets the deceleration. Before the first slide is flagged the
// axles creep, faster than the train but within the reference's limits, and
// the estimate read that as a train braking too hard: the slide rule held
// up to 0.65 m/s^2 less force through the slide. At the flag the estimate
// and the correction go back to before the creep, and no less force after:
// what is left is what the estimate held then (the running resistance of
// 140 km/h, some 0.05 m/s^2, and the build-up). Between slides the wheels
// recover, and d's rate, held from the first slide on, does not learn that.
// Under WSP cycling the stop is chaotic (1,412-1,431 m over seeds 1-8,
// nominal's 1,421-1,436 m), and so are the valve actions: their sum over 8
// seeds is 0.98 to 1.04 of nominal's from one set of 8 seeds to the next, so
// they are judged over 40 (1.010).
TEST(Adaptive, OnAPoorRailTheCreepBeforeASlideTakesNoForceAwayAndTheValvesWearAsNominals) {
  unsigned adaptive_valves = 0, nominal_valves = 0;
  double most_taken_away = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const auto s = seeded("antiskid-low-adhesion", seed);
    const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}, true);
    const auto n = bpl::run_lockstep(s, bc::Mode::nominal, brake::config::GatewayConfig{}).metrics;
    ASSERT_TRUE(a.metrics.stopped) << seed;
    EXPECT_LT(a.metrics.stop_distance_m, 1.06 * n.stop_distance_m) << seed;
    adaptive_valves += a.metrics.valve_actions;
    nominal_valves += n.valve_actions;
    // From once the first slide is flagged (2 s) until the target tapers off for the stop.
    for (const auto& p : a.trace)
      if (p.time_s > 3 && p.speed_mps > 10) most_taken_away = std::max(most_taken_away, p.beta_hat_final);
  }
  std::printf("valve actions over seeds 1-40: adaptive %u, nominal %u; most force taken away %.3f m/s^2\n",
              adaptive_valves, nominal_valves, most_taken_away);
  EXPECT_LE(adaptive_valves, 1.05 * nominal_valves);
  EXPECT_LE(most_taken_away, 0.10);
}

// Rail of every adhesion from 0.05 to 0.13 under weak, nominal and strong
// pads, level and 20 per mille up and down (plant/campaigns/poor-rail.toml):
// the adaptive mode stops no more than 4 % beyond nominal's stop or the
// ideal one, whichever is longer (2.0 % at most), and wears the valves
// less than nominal (0.62 of its actions). Holding
// what the creep before a slide made it learn, it stopped up to 23 % beyond
// and took 1.5 times nominal's valve actions.
TEST(Adaptive, OnRailOfAnyPoorAdhesionItStopsAsNominalDoesAndWearsTheValvesLess) {
  const auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/poor-rail.toml",
                                    BRAKE_SOURCE_DIR "/plant/scenarios", brake::config::GatewayConfig{});
  const auto results = bpl::run_campaign(c, {}, 2);
  const auto same_train = [&](const bpl::CampaignRun& a, const bpl::CampaignRun& b) {
    return a.base == b.base && a.combination == b.combination && a.draw == b.draw && a.seed == b.seed;
  };
  unsigned adaptive_valves = 0, nominal_valves = 0;
  double worst = 0;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto a = c.run(i);
    if (a.mode != bc::Mode::adaptive) continue;
    for (std::size_t j = 0; j < c.runs(); ++j) {
      const auto n = c.run(j);
      if (n.mode != bc::Mode::nominal || !same_train(a, n)) continue;
      const auto& ma = results[i].metrics;
      const auto& mn = results[j].metrics;
      ASSERT_TRUE(ma.stopped) << i;
      const double ideal_m = ma.stop_distance_m - ma.stop_distance_error_m;
      worst = std::max(worst, ma.stop_distance_m / std::max(mn.stop_distance_m, ideal_m));
      adaptive_valves += ma.valve_actions;
      nominal_valves += mn.valve_actions;
    }
  }
  std::printf("stop over the longer of nominal's and the ideal: at most %.3f; valve actions adaptive %u, nominal %u\n",
              worst, adaptive_valves, nominal_valves);
  EXPECT_LE(worst, 1.04);
  EXPECT_LT(adaptive_valves, nominal_valves);
}

// The 8-car all-motor train on rail at 0.07, 20 per mille down: every axle
// slides alike all through the stop, and each slide is flagged only once the
// axles have crept away together, the reference speed with them. That creep
// reads as a train braking too hard. Near the stop it took the correction to
// 1 m/s^2 less force, the slide's flag held it there, and the train gathered
// speed downhill for 4 s (seeds 1-3: -0.15 m/s^2). At every slide, not only
// the first, the correction goes back to no less force than before the creep:
// what the creep still takes away before the flag (up to 0.68 m/s^2 for a
// moment) no longer stays, and the train brakes at 0.12 m/s^2 or more
// (nominal: 0.10), its stop 4.5-5.1 % beyond nominal's (it was 5.3-5.9 %).
// The load reading is right and the pads are the model's: short of its target
// on rail that slides, the loop asks for more force in vain, which is no
// measure of the mass (load_implausible was raised in every run, in decel on
// two seeds of three).
TEST(Adaptive, OnAnEightCarTrainThatSlidesAllTheStopTheBrakeIsNeverTakenAway) {
  const auto eight = brake::config::load_gateway_config(BRAKE_SOURCE_DIR "/plant/trains/eight-car-all-motor.toml");
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto s = written("name = \"poor-rail-downhill\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 140\n"
                           "ed_enabled = true\n[adhesion]\nmu = 0.07\n[friction]\nconstant = 0.35\n"
                           "[track]\ngradient_per_mille = -20\n[command]\nmode = \"service\"\nlevel = 100\n",
                           seed);
    const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, eight, true);
    const auto n = bpl::run_lockstep(s, bc::Mode::nominal, eight).metrics;
    ASSERT_TRUE(a.metrics.stopped) << seed;
    double least_decel = 1;
    for (const auto& p : a.trace)
      if (p.time_s > 5 && p.speed_mps > 0.3) least_decel = std::min(least_decel, p.decel_mps2);
    std::printf("seed %u: least deceleration %.3f m/s^2; stop %.0f m, nominal's %.0f m\n", seed, least_decel,
                a.metrics.stop_distance_m, n.stop_distance_m);
    EXPECT_GT(least_decel, 0.05) << seed;
    EXPECT_LT(a.metrics.stop_distance_m, 1.06 * n.stop_distance_m) << seed;
    EXPECT_FALSE(a.faults_raised & brake::proto::fault_load_implausible) << seed;
    const auto d = bpl::run_lockstep(s, bc::Mode::decel, eight);
    EXPECT_FALSE(d.faults_raised & brake::proto::fault_load_implausible) << seed;
  }
}

// A steep hand-over: two motor cars' 90 kN fade out between 10 and 3 km/h,
// some 90 kN/s at 1 m/s^2 (plant/trains/four-car-strong-motors.toml).
// EP sent a dead time and lag ahead met the fade's corners a lag early and
// late: over the target mid-fade, under it at its end, up to 0.077 on seeds
// 1-3. With the lag inverted and ED sent its fade a lag ahead: 0.036.
// Nominal, which waits for EP to fill what ED no longer gives: 0.27 under.
TEST(Adaptive, WhereStrongMotorsFadeFastTheHandOverToEpKeepsTheTarget) {
  const auto four = brake::config::load_gateway_config(BRAKE_SOURCE_DIR "/plant/trains/four-car-strong-motors.toml");
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto s = written("name = \"hand-over\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 40\n"
                           "ed_enabled = true\n[command]\nmode = \"service\"\nlevel = 100\n",
                           seed);
    double worst = 0, nominal_worst = 0;
    for (const auto mode : {bc::Mode::adaptive, bc::Mode::nominal}) {
      const auto r = bpl::run_lockstep(s, mode, four, true);
      ASSERT_TRUE(r.metrics.stopped) << seed;
      const auto off = through_hand_over(r.trace, 12);
      (mode == bc::Mode::adaptive ? worst : nominal_worst) = std::max(off.under, off.over);
    }
    std::printf("seed %u: through the hand-over within %.3f m/s^2 of the target (nominal %.3f)\n", seed, worst,
                nominal_worst);
    EXPECT_LT(worst, 0.045) << seed;
    EXPECT_GT(nominal_worst, 0.2) << seed;  // the hand-over is as steep as it says
  }
}

// A motor bogie cut out mid-brake keeps what it had, and what its target
// grows by in the hand-over goes to the other bogies, later than it is
// planned. ED, at its fade, fills some of that by trailing its request: sent
// its fade a lag ahead there too, it would not, and the train under-braked
// through the hand-over by 0.083-0.088 (seeds 1-3) instead of 0.053-0.057.
TEST(Adaptive, WithAMotorBogieCutOutEdStillFillsWhatThatBogieLacksInTheHandOver) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto s = written("name = \"cut-out\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 60\n"
                           "ed_enabled = true\n[command]\nmode = \"service\"\nlevel = 100\n"
                           "[actual]\ncut_out_at_s = { 1 = 10 }\ntacho_pulses_per_rev = 90\n",
                           seed);
    const auto r = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}, true);
    ASSERT_TRUE(r.metrics.stopped) << seed;
    EXPECT_LT(through_hand_over(r.trace, 18).under, 0.07) << seed;
  }
}

// The fleet without its faults (plant/campaigns/fleet-healthy.toml): 1,000
// trains, each with every deviation of service scattered, on -30..+30 per
// mille. Issue 11's fleet goal holds on them: after the build-up within 0.10
// to p99 (0.069), better than decel at p50, p95 and p99, and with no more
// valve actions than nominal (351 against 359 at p50, fewer at p99). With
// the faults (fleet.toml) 20 of the 54 trains whose faults act in the brake
// go beyond 0.10 in this mode, and every one in decel: a bogie or a traction
// unit lost at once is answered only after the cylinders' dead time and lag.
TEST(Adaptive, OnTheFleetWithoutItsFaultsItHoldsATenthToP99AndWearsTheValvesNoMoreThanNominal) {
  const auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/fleet-healthy.toml",
                                    BRAKE_SOURCE_DIR "/plant/scenarios", brake::config::GatewayConfig{});
  const auto summaries = bpl::summarise(c, bpl::metrics_of(bpl::run_campaign(c, {}, 2)));
  auto of = [&](bc::Mode mode, std::string_view metric) -> bpl::Distribution {
    const auto s = std::find_if(summaries.begin(), summaries.end(), [&](const auto& m) { return m.mode == mode; });
    const auto k = std::find_if(bpl::kCampaignMetrics.begin(), bpl::kCampaignMetrics.end(),
                                [&](const auto& m) { return m.name == metric; });
    if (s == summaries.end() || k == bpl::kCampaignMetrics.end()) {
      ADD_FAILURE() << "no " << metric << " in the campaign's summary of mode " << static_cast<int>(mode);
      return {};
    }
    EXPECT_EQ(s->not_stopped, 0u);
    return s->metrics[static_cast<std::size_t>(k - bpl::kCampaignMetrics.begin())];
  };
  const auto adaptive = of(bc::Mode::adaptive, "max_inst_decel_diff_after_buildup");
  const auto decel = of(bc::Mode::decel, "max_inst_decel_diff_after_buildup");
  const auto valves = of(bc::Mode::adaptive, "valve_actions");
  const auto nominal_valves = of(bc::Mode::nominal, "valve_actions");
  std::printf("after build-up p50/p95/p99: adaptive %.3f/%.3f/%.3f, decel %.3f/%.3f/%.3f; "
              "valve actions p50/p99: adaptive %.0f/%.0f, nominal %.0f/%.0f\n",
              adaptive.p50, adaptive.p95, adaptive.p99, decel.p50, decel.p95, decel.p99, valves.p50, valves.p99,
              nominal_valves.p50, nominal_valves.p99);
  EXPECT_LE(adaptive.p99, 0.10);
  EXPECT_LT(adaptive.p50, decel.p50);
  EXPECT_LT(adaptive.p95, decel.p95);
  EXPECT_LT(adaptive.p99, decel.p99);
  EXPECT_LE(valves.p50, 1.05 * nominal_valves.p50);
  EXPECT_LT(valves.p99, nominal_valves.p99);
}

// Cylinders that fill faster than the gateway's model of them
// (plant/campaigns/cylinder-model.toml: 40 fleet trains at 0.6 and 0.8 x the
// model's lag, at 30-140 km/h on -30..+30 per mille). A reading ahead of the
// model on its way to the target is what the bogie delivers, and the
// estimate counts it so (0.086 and 0.075 at worst after the build-up).
// Counted at the model's pressure, the force they gave early read as a
// train braking too hard, and after the build-up it fell short by up to
// 0.159 and 0.114.
TEST(Adaptive, CylindersFasterThanTheirModelLeaveNoShortfallAfterTheBuildUp) {
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/cylinder-model.toml",
                              BRAKE_SOURCE_DIR "/plant/scenarios", brake::config::GatewayConfig{});
  c.modes = {bc::Mode::adaptive};
  const auto results = bpl::run_campaign(c, {}, 2);
  std::size_t judged = 0;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const double lag = std::stod(c.grid_text(0, c.grid_value(c.run(i), 0)));
    if (lag > 0.9) continue;
    ++judged;
    const auto& m = results[i].metrics;
    ASSERT_TRUE(m.stopped) << lag << " seed " << c.run(i).seed;
    EXPECT_LE(std::abs(m.max_inst_decel_diff_after_buildup), 0.10) << lag << " seed " << c.run(i).seed;
  }
  EXPECT_EQ(judged, 80u);
}

// 60 m of wet rail: every axle slides, the WSP dumps, and the reference
// speed carries on through the slide and catches up after it. Learning from
// that, or from what the filters held of it, read as a weak train; so did the
// cylinders refilling after the dump, which the cylinders' model does not
// know of: the correction over-braked the dry rail after the patch by up to
// 0.08 m/s^2 (decel, the paper's method: 0.09 over seeds 1-8). The estimate
// learns from rolling axles only, its filters start afresh after a slide,
// and a bogie counts by what it measures until it has refilled (0.039-0.049).
// Under WSP cycling the valve actions are chaotic from seed to seed (adaptive
// 163-249, decel 158-210): they are judged summed (1,571 against 1,503).
TEST(Adaptive, AfterAWetPatchTheTrainDoesNotOverBrakeOnTheDryRail) {
  unsigned adaptive_valves = 0, decel_valves = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto s = seeded("wet-patch", seed);
    const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}).metrics;
    const auto d = bpl::run_lockstep(s, bc::Mode::decel, brake::config::GatewayConfig{}).metrics;
    const auto n = bpl::run_lockstep(s, bc::Mode::nominal, brake::config::GatewayConfig{}).metrics;
    ASSERT_TRUE(a.stopped) << seed;
    EXPECT_LE(std::abs(a.max_inst_decel_diff), 0.06) << seed;
    EXPECT_LT(std::abs(a.max_inst_decel_diff), std::abs(d.max_inst_decel_diff)) << seed;
    EXPECT_LT(a.stop_distance_m, n.stop_distance_m) << seed;  // the slide made every mode's stop long
    adaptive_valves += a.valve_actions;
    decel_valves += d.valve_actions;
  }
  EXPECT_LE(adaptive_valves, 1.05 * decel_valves);
}

// The same patch, then 20 per mille up: once the rail has carried the brake
// for adaptive_creep_release_s the correction may take away force again,
// and the train follows its target up the hill (within 0.05; decel 0.09,
// nominal 0.26). Held to what it was before the slide, it over-braked by
// the gradient, 0.2 m/s^2, to the stop.
TEST(Adaptive, AfterAWetPatchOnToAnUphillTheTrainFollowsItsTargetAgain) {
  auto s = bpl::parse_scenario("name = \"wet-patch-uphill\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 100\n"
                               "[adhesion]\nmu = [[0, 0.25], [100, 0.25], [101, 0.06], [160, 0.06], [161, 0.25]]\n"
                               "[track]\ngradient_per_mille = [[0, 0], [170, 0], [171, 20], [5000, 20]]\n"
                               "[command]\nmode = \"service\"\nlevel = 100\n",
                               "wet-patch-uphill.toml");
  const auto worst_from_12s = [&](bc::Mode mode) {
    double worst = 0;
    for (const auto& p : bpl::run_lockstep(s, mode, brake::config::GatewayConfig{}, true).trace)
      if (p.time_s > 12 && p.speed_mps > 3) worst = std::max(worst, std::abs(p.decel_mps2 - p.target_decel_mps2));
    return worst;
  };
  for (unsigned seed = 1; seed <= 3; ++seed) {
    s.seed = seed;
    const double adaptive = worst_from_12s(bc::Mode::adaptive);
    EXPECT_LE(adaptive, 0.06) << seed;
    EXPECT_LT(adaptive, worst_from_12s(bc::Mode::decel)) << seed;
  }
}

// A stop from 20 km/h is over within the build-up and the estimate's first
// seconds: EP sent the target's ramp a dead time ahead keeps the train within
// 0.06 of its target after the build-up (nominal's build-up: 0.16 short).
// The estimate still converges then, and where the cylinders' model runs
// ahead of the cylinders that reads as a strong train: taken as a trend and
// followed within the inner band (a rule for after decel's delay), the
// train fell 0.067 short.
TEST(Adaptive, AShortStopIsWithinSixHundredthsOfItsTargetAfterTheBuildUp) {
  auto s = bpl::parse_scenario("name = \"stop-from-20\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 20\n"
                               "[command]\nmode = \"service\"\nlevel = 100\n",
                               "stop-from-20.toml");
  for (unsigned seed = 1; seed <= 8; ++seed) {
    s.seed = seed;
    const auto m = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}).metrics;
    ASSERT_TRUE(m.stopped) << seed;
    EXPECT_LE(std::abs(m.max_inst_decel_diff_after_buildup), 0.06) << seed;
  }
}

// A transducer that reads high must not hold ED back: the hand-over asks ED
// for what EP gives by the lower of the reading and the cylinder's model.
// Trusting the reading, this stop was 20 % long (nominal: 11 %, the bogie vents and is failed).
TEST(Adaptive, ATransducerStuckHighDoesNotMakeABlendedStopShort) {
  const auto s = bpl::parse_scenario("name = \"stuck-high-blended\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 140\n"
                                     "ed_enabled = true\n[command]\nmode = \"service\"\nlevel = 100\n"
                                     "[actual]\npressure_sensor_stuck_kpa = { 2 = 600 }\n",
                                     "stuck-high-blended.toml");
  const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}).metrics;
  const auto n = bpl::run_lockstep(s, bc::Mode::nominal, brake::config::GatewayConfig{}).metrics;
  ASSERT_TRUE(a.stopped);
  EXPECT_LT(a.stop_distance_error_pct, 6.0);
  EXPECT_LT(a.stop_distance_error_pct, n.stop_distance_error_pct + 3.0);
  EXPECT_GT(a.avg_decel_diff, -0.1);
}

// A traction unit that trips reports a fault and is asked for nothing, but
// its force fades with the unit's lag. Counted as gone at once, the force it
// still gave read as a train braking too hard, and the correction took up to
// 0.05 m/s^2 more force away just as EP had to make up for ED. The dip
// itself (0.41 m/s^2 here, in every mode) is EP's dead time and fill.
TEST(Adaptive, WhenATractionUnitTripsTheCorrectionTakesNoForceAway) {
  auto s = bpl::parse_scenario("name = \"ed-trip\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 140\n"
                               "ed_enabled = true\n[command]\nmode = \"service\"\nlevel = 100\n"
                               "[actual]\ned_trip_at_s = { 1 = 10 }\n",
                               "ed-trip.toml");
  for (unsigned seed = 1; seed <= 3; ++seed) {
    s.seed = seed;
    const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}, true);
    ASSERT_TRUE(a.metrics.stopped) << seed;
    EXPECT_EQ(a.ed_cars_tripped, 1u) << seed;  // the model names the unit it tripped
    double before = 0, most_taken_after = -1;  // force taken away, m/s^2
    for (const auto& p : a.trace) {
      if (p.time_s < 10) before = p.beta_hat_final;
      else if (p.time_s < 12) most_taken_after = std::max(most_taken_after, p.beta_hat_final);
    }
    EXPECT_LE(most_taken_after, before + 0.01) << seed;
  }
}

// ATO station stops against the jerk-limited target, closer than decel: ED
// is sent the target's ramps ahead by its lag. On ato-1 the worst moment is
// the step from 0.7 to 0.9 m/s^2 at 50 km/h: ED is at its limit there, and
// the 0.2 s jerk-limited ramp is over before EP's dead time (0.3 s) is
// (0.133, decel 0.174). On ato-2 it is the step down from 0.8 to 0.55 m/s^2
// at 17 km/h, as ED's fade begins: EP, filled for the fade ahead, exhausts
// more slowly than the cylinders' model says, and ED fills by the model
// (0.075, decel 0.161).
TEST(Adaptive, AtoStopsFollowTheJerkLimitedTargetCloserThanDecel) {
  for (const auto& [name, bound] : {std::pair{"ato-1", 0.14}, std::pair{"ato-2", 0.10}}) {
    const auto s = bpl::find_scenario(name, BRAKE_SOURCE_DIR "/plant/scenarios");
    const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}).metrics;
    const auto d = bpl::run_lockstep(s, bc::Mode::decel, brake::config::GatewayConfig{}).metrics;
    EXPECT_LE(std::abs(a.max_inst_decel_diff_jerk_limited), bound) << name;
    EXPECT_LT(std::abs(a.max_inst_decel_diff_jerk_limited), std::abs(d.max_inst_decel_diff_jerk_limited) - 0.03) << name;
    EXPECT_LT(std::abs(a.avg_decel_diff_jerk_limited), 0.01) << name;
  }
}

// The weakest corner of the paper's envelope: pads at 0.25, a crush-loaded
// train reported empty, 35 per mille downhill. Its command never becomes
// certain in absolute terms (it scales with 1/k^2); waiting for it left this
// train without correction (stop +152 %, as nominal). At the latest after
// decel's delay the mode acts, and brakes it no worse than decel.
TEST(Adaptive, TheWeakestTrainOfTheEnvelopeIsCorrectedNoLaterThanDecelWouldAndNoWorse) {
  const auto s = bpl::parse_scenario("name = \"weakest\"\n[train]\nload = \"AW3\"\nreported_load = \"AW0\"\n"
                                     "initial_speed_kmh = 140\ned_enabled = true\n[command]\nmode = \"service\"\n"
                                     "level = 100\n[friction]\nconstant = 0.25\n[track]\ngradient_per_mille = -35\n"
                                     "[sensors]\npressure_gain = 1.08\n",
                                     "weakest.toml");
  const auto a = bpl::run_lockstep(s, bc::Mode::adaptive, brake::config::GatewayConfig{}).metrics;
  const auto d = bpl::run_lockstep(s, bc::Mode::decel, brake::config::GatewayConfig{}).metrics;
  ASSERT_TRUE(a.stopped);
  EXPECT_LE(a.stop_distance_error_pct, d.stop_distance_error_pct + 2.0);
  EXPECT_GE(a.avg_decel_diff, d.avg_decel_diff - 0.02);
}
