// Beyond the paper's bench: a configured 8-car train, the bus's timing,
// campaigns (each run is its scenario run alone), and the metrics the paper
// does not have, against physics.
#include <gtest/gtest.h>

#include <cmath>

#include "brake/plant/lockstep.hpp"
#include "campaign_report.hpp"
#include "report.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

const std::string kScenarios = BRAKE_SOURCE_DIR "/plant/scenarios";
const std::string kEightCars = BRAKE_SOURCE_DIR "/plant/trains/eight-car-all-motor.toml";

bpl::Metrics run(const bpl::Scenario& s, bc::Mode mode, const brake::config::GatewayConfig& train = {}) {
  return bpl::run_lockstep(s, mode, train).metrics;
}

bpl::Scenario with(const std::string& name, const std::string& extra) {
  return bpl::parse_scenario(brake::config::read_file(kScenarios + "/" + name + ".toml") + extra,
                             kScenarios + "/" + name + ".toml");
}

}  // namespace

TEST(ConfiguredTrain, EightCarsAllMotorCloseTheLoopOnFriction05AsTheTwoCarTrainDoes) {
  const auto eight = brake::config::load_gateway_config(kEightCars);
  ASSERT_EQ(eight.control.train.car_count, 8u);
  const auto s = bpl::find_scenario("friction-0.5", kScenarios);
  const auto d = run(s, bc::Mode::decel, eight), n = run(s, bc::Mode::nominal, eight);
  EXPECT_TRUE(d.stopped && n.stopped);
  EXPECT_LE(std::abs(d.avg_decel_diff), 0.1);
  EXPECT_LE(std::abs(d.max_inst_decel_diff), 0.12);
  // The open-loop error is the friction's (0.5 against 0.34/0.36), whatever the train's length.
  const auto n2 = run(s, bc::Mode::nominal);
  EXPECT_NEAR(n.avg_decel_diff, n2.avg_decel_diff, 0.06);
  EXPECT_GT(n.avg_decel_diff, 0.3);
  // Sixteen bogies, each with its valves working.
  EXPECT_GT(d.valve_actions, 4 * run(s, bc::Mode::decel).valve_actions / 2);
  // A scenario naming the 8-car train runs on it without being told.
  const auto named = bpl::parse_scenario("name = \"friction-0.5\"\n[train]\nconfig = \"" + kEightCars +
                                             "\"\nload = \"AW3\"\n[friction]\nconstant = 0.5\n",
                                         "f.toml");
  EXPECT_EQ(bpl::metrics_json("f", "decel", run(named, bc::Mode::decel)), bpl::metrics_json("f", "decel", d));
}

TEST(BusTiming, A1MbitBusMovesTheEightCarDecelMetricsLittle) {
  const auto eight = brake::config::load_gateway_config(kEightCars);
  const auto ideal = run(bpl::find_scenario("friction-0.5", kScenarios), bc::Mode::decel, eight);
  for (const char* bus : {"bitrate_kbps = 1000\ngateway_phase_ms = 0\n", "bitrate_kbps = 1000\ngateway_phase_ms = 5\n",
                          "bitrate_kbps = 500\ngateway_phase_ms = 5\n"}) {
    const auto timed = run(with("friction-0.5", std::string("[bus]\n") + bus), bc::Mode::decel, eight);
    EXPECT_TRUE(timed.stopped) << bus;
    EXPECT_NEAR(timed.avg_decel_diff, ideal.avg_decel_diff, 0.01) << bus;
    EXPECT_NEAR(timed.max_inst_decel_diff, ideal.max_inst_decel_diff, 0.03) << bus;
    EXPECT_NEAR(timed.stop_distance_m, ideal.stop_distance_m, 0.005 * ideal.stop_distance_m) << bus;
  }
}

// Fast braking asks a constant 1.2 m/s^2, reached at the jerk limit of 1 m/s^3
// in 1.2 s: the ideal train loses 0.72 m/s and travels v0*1.2 - 0.288 m on
// the ramp, then v1^2 / 2.4 m.
TEST(Metrics, TheIdealTrainFollowsTheJerkLimitedTargetExactly) {
  const auto s = bpl::parse_scenario("name = \"fast\"\n[train]\ninitial_speed_kmh = 100\n[command]\nmode = \"fast\"\n",
                                     "fast.toml");
  const auto m = run(s, bc::Mode::nominal);
  const double v0 = 100 / 3.6, v1 = v0 - 0.72;
  const double ideal = v0 * 1.2 - 0.288 + v1 * v1 / 2.4;
  EXPECT_NEAR(m.stop_distance_m - m.stop_distance_error_m, ideal, 0.05);
  EXPECT_NEAR(m.stop_distance_error_pct, 100 * m.stop_distance_error_m / ideal, 0.01);
  // The real train's brakes need time to build up: it stops later than the ideal one.
  EXPECT_GT(m.stop_distance_error_m, 5);
}

TEST(Metrics, AfterTheBuildUpCountsTheDecelModesSwitchOnAndContainsTheWindowFrom8s) {
  for (const char* name : {"friction-0.5", "uphill-25", "ato-1", "table2-fast-blended"}) {
    const auto s = bpl::find_scenario(name, kScenarios);
    for (auto mode : {bc::Mode::decel, bc::Mode::nominal}) {
      const auto m = run(s, mode);
      EXPECT_GE(std::abs(m.max_inst_decel_diff_after_buildup), std::abs(m.max_inst_decel_diff)) << name;
    }
  }
  // friction-0.5: until 4 s decel brakes as nominal does, 0.4 too hard.
  const auto d = run(bpl::find_scenario("friction-0.5", kScenarios), bc::Mode::decel);
  EXPECT_LT(std::abs(d.max_inst_decel_diff), 0.12);
  EXPECT_GT(d.max_inst_decel_diff_after_buildup, 0.3);
  // ATO's steps: against the jerk-limited target the error is smaller than against the raw step.
  const auto ato = run(bpl::find_scenario("ato-1", kScenarios), bc::Mode::decel);
  EXPECT_LT(std::abs(ato.max_inst_decel_diff_jerk_limited), std::abs(ato.max_inst_decel_diff_after_buildup));
}

// The summary counts, per mode, the bogies the model made faulty, how many
// of them the gateway failed, and the bogies it failed that were not faulty.
TEST(Campaign, TheSummaryTalliesWhatSupervisionFoundOfTheFaultsTheModelMade) {
  const auto c = bpl::parse_campaign(R"(name = "cut-out"
scenarios = ["table2-full-service-pneumatic"]
modes = ["nominal", "decel"]
[grid]
"actual.cut_out_at_s" = [{ 2 = 0 }, { 2 = 1000 }]
)",
                                     BRAKE_SOURCE_DIR "/plant/campaigns/cut-out.toml", kScenarios, {});
  const auto tallies = bpl::tally_supervision(c, bpl::run_campaign(c, {}, 2));
  ASSERT_EQ(tallies.size(), 2u);
  for (const auto& t : tallies) {
    EXPECT_EQ(t.faulty, 1u);  // the cut-out from the start; the one due at 1,000 s never begins
    EXPECT_EQ(t.found, 1u);
    EXPECT_EQ(t.failed_not_faulty, 0u);
  }
}

TEST(Campaign, EachRunIsItsScenarioRunAloneWhateverTheThreads) {
  const auto c = bpl::parse_campaign(R"(name = "small"
scenarios = ["friction-0.5"]
seeds = [2, 5]
[grid]
"train.load" = ["AW1", "AW3"]
"actual.friction_factor" = [0.9, [1.0, 1.1, 1.0, 0.8]]
)",
                                     BRAKE_SOURCE_DIR "/plant/campaigns/small.toml", kScenarios, {});
  ASSERT_EQ(c.runs(), 16u);
  const auto results = bpl::run_campaign(c, {}, 3);
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto r = c.run(i);
    const std::string load = c.grid_value(r, 0) == 0 ? "AW1" : "AW3";
    const std::string factor = c.grid_value(r, 1) == 0 ? "0.9" : "[1.0, 1.1, 1.0, 0.8]";
    // The same train written by hand.
    const auto by_hand = bpl::parse_scenario(
        "name = \"friction-0.5\"\n[train]\nload = \"" + load + "\"\ninitial_speed_kmh = 140\n[friction]\nconstant = 0.5\n"
        "[command]\nmode = \"service\"\nlevel = 100\n[sensors]\nseed = " + std::to_string(r.seed) +
            "\n[actual]\nfriction_factor = " + factor + "\n",
        kScenarios + "/friction-0.5.toml");
    const auto alone = bpl::run_lockstep(by_hand, r.mode, {});
    EXPECT_EQ(bpl::metrics_json("x", "m", results[i].metrics), bpl::metrics_json("x", "m", alone.metrics)) << i;
    // Its JSON line carries what the gateway raised, as brake-sim --json does for the run alone.
    const auto line = bpl::campaign_run_json(c, i, results[i]);
    EXPECT_EQ(line.at("faults"), bpl::run_json("x", "m", alone).at("faults")) << i;
    EXPECT_EQ(line.at("failed_bogies"), alone.bogies_failed) << i;
  }
}

// A wheel worn 3 % reads 3 % fast; uncalibrated it became the reference and
// the others read as sliding at speed, so decel mode held beta_hat and
// braked 0.47 too hard (measured before the gateway calibrated wheels). Worn
// wheels, with phonic-wheel sensors or without, change decel's figures little.
TEST(TrueTrain, WornWheelsKeepDecelInThePapersEnvelope) {
  const auto base = run(bpl::find_scenario("friction-0.5", kScenarios), bc::Mode::decel);
  for (const char* actual : {"wheel_diameter_factor = { 1 = 0.97 }\n",
                             "wheel_diameter_factor = [0.97, 1, 0.99, 1, 1, 0.98, 1, 0.975]\ntacho_pulses_per_rev = 90\n"}) {
    const auto d = run(with("friction-0.5", std::string("[actual]\n") + actual), bc::Mode::decel);
    EXPECT_LE(std::abs(d.max_inst_decel_diff), 0.12) << actual;
    EXPECT_NEAR(d.avg_decel_diff, base.avg_decel_diff, 0.03) << actual;
  }
}

// A transducer stuck high reads as a brake from the first period: the wheels
// were compared only while the measured force was below any rail's limit, so
// they never were, the worn wheel became the reference and every other axle
// read as sliding through the whole brake, holding the correction off. Decel
// stopped 379 % long downhill (+12 % without the worn wheel). The wheels are
// now compared while the force sent can have reached no cylinder.
TEST(TrueTrain, AWornWheelIsFoundWhenATransducerStuckHighReadsABrakeFromTheStart) {
  const std::string train =
      "name = \"stuck-high-worn-wheel\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 70\n"
      "[command]\nmode = \"service\"\nlevel = 35\n[track]\ngradient_per_mille = -30\n"
      "[actual]\npressure_sensor_stuck_kpa = { 2 = 450 }\n";
  const auto worn = bpl::parse_scenario(train + "wheel_diameter_factor = { 1 = 0.96 }\n", "worn.toml");
  const auto unworn = bpl::parse_scenario(train, "unworn.toml");
  for (const auto mode : {bc::Mode::decel, bc::Mode::adaptive}) {
    const auto w = run(worn, mode), r = run(unworn, mode);
    EXPECT_TRUE(w.stopped);
    EXPECT_NEAR(w.avg_decel_diff, r.avg_decel_diff, 0.01) << static_cast<int>(mode);
    EXPECT_NEAR(w.stop_distance_error_pct, r.stop_distance_error_pct, 1.0) << static_cast<int>(mode);
  }
}

// Wheels further apart than any two within their wear limits (0.90 against
// 1.02: 13 %) are not learnt. The worn pair reads 13 % fast and is the
// reference; every other axle stays below it with no WSP flag, which is no
// slide, so the correction acts (it held off all brake long: decel 0.25 short
// on average, 116 % long). What is left is the reference's own error: it and
// its deceleration read 13 % high, so the train brakes about target / 1.13.
TEST(TrueTrain, WheelsBeyondTheCalibrationDoNotHoldTheCorrectionOff) {
  const auto s = bpl::parse_scenario(
      "name = \"wheels-apart\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 100\ned_enabled = true\n"
      "[command]\nmode = \"service\"\nlevel = 40\n[track]\ngradient_per_mille = -30\n"
      "[actual]\ntacho_pulses_per_rev = 90\nfriction_factor = 0.7\n"
      "wheel_diameter_factor = [0.9, 0.9, 1.02, 1.02, 1.02, 1.02, 1.02, 1.02]\n",
      "wheels-apart.toml");
  for (const auto mode : {bc::Mode::decel, bc::Mode::adaptive}) {
    const auto m = run(s, mode);
    EXPECT_TRUE(m.stopped);
    EXPECT_GT(m.avg_decel_diff, -0.1) << static_cast<int>(mode);
    EXPECT_LT(m.stop_distance_error_pct, 25) << static_cast<int>(mode);
  }
}

// Below 5 m/s the wheels are not compared (pulse timing is coarse), so on a
// stop from 16 km/h an 8-car train's 32 wheels read their wear (1.5 % apart)
// and their phonic wheels' dips, and some axle was always below the
// reference: the train counted as sliding and the adaptive correction was
// held off for seconds (on seeds 1, 3, 4, 5 it stopped 68-95 % long against
// 40 % with wheels all alike, the rest being a weak train's build-up).
TEST(TrueTrain, OnASlowStopWornWheelsAndPhonicDipsDoNotHoldTheCorrectionOff) {
  const auto eight = brake::config::load_gateway_config(kEightCars);
  const std::string train =
      "name = \"slow-stop\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 16\n[command]\nmode = \"service\"\n"
      "level = 66\n[track]\ngradient_per_mille = -20\n[actual]\ntacho_pulses_per_rev = 90\nfriction_factor = 0.7\n";
  const auto alike = run(bpl::parse_scenario(train, "alike.toml"), bc::Mode::adaptive, eight);
  for (const int seed : {1, 3, 4, 5}) {
    const auto worn = run(bpl::parse_scenario(train + "[variation]\nwheel_diameter_factor = 0.015\n[sensors]\nseed = " +
                                                  std::to_string(seed) + "\n",
                                              "worn.toml"),
                          bc::Mode::adaptive, eight);
    EXPECT_NEAR(worn.stop_distance_error_pct, alike.stop_distance_error_pct, 3.0) << seed;
    EXPECT_NEAR(worn.avg_decel_diff, alike.avg_decel_diff, 0.01) << seed;
  }
}

// The PI reference's proportional term passes the measured deceleration's
// scatter (phonic wheels: some 0.05 m/s^2) to the bogie targets. At kp = 0.5
// that moved every bogie by several kPa, past its hold band, all the time:
// on the healthy fleet 5.2 times nominal's valve actions (p50 1,854 against
// 359) for a max from 8 s better by 0.004. At 0.1 it is 1.4 times.
TEST(RealTrain, ThePiReferenceDoesNotPassThePhonicWheelsScatterToTheValves) {
  // The first 20 trains of the shipped healthy fleet.
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/fleet-healthy.toml", kScenarios, {});
  c.modes = {bc::Mode::nominal, bc::Mode::pi};
  c.seeds.resize(20);
  const auto results = bpl::run_campaign(c, {}, 2);
  double nominal = 0, pi = 0;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto& m = results[i].metrics;
    if (c.run(i).mode != bc::Mode::pi) {
      nominal += m.valve_actions;
      continue;
    }
    pi += m.valve_actions;
    EXPECT_LE(std::abs(m.avg_decel_diff), 0.12) << c.run(i).seed;
  }
  std::cout << "valve actions over 20 fleet trains: pi " << pi << ", nominal " << nominal << "\n";
  EXPECT_LT(pi, 1.6 * nominal);
}
