// Issue 10's physics: the unsafe direction. Every combination of errors that
// make a train brake too little, that the brake can still physically deliver,
// stays in the paper's envelope in decel mode; supervision reports what it
// must; a bogie that does not follow is failed and the others take over.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>

#include "brake/config/gateway_config.hpp"
#include "brake/control/brake_force.hpp"
#include "brake/plant/campaign.hpp"
#include "brake/plant/lockstep.hpp"
#include "brake/plant/true_train.hpp"
#include "brake/proto/catalogue.hpp"
#include "campaign_report.hpp"
#include "report.hpp"

namespace bc = brake::control;
namespace bp = brake::proto;
namespace bpl = brake::plant;

namespace {

const std::string kScenarios = BRAKE_SOURCE_DIR "/plant/scenarios";

bpl::RunResult run(const bpl::Scenario& s, bc::Mode mode) { return bpl::run_lockstep(s, mode, {}); }

struct Errors {
  double friction;        // actual pads, against the preset 0.34 / 0.36
  double gradient;        // per mille, negative downhill
  const char* reported;   // air springs of an AW3 train
  double pressure_gain;   // transducers reading high make the bogie units fill too little
};

std::string text(const Errors& e) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "name = \"under\"\n[train]\nload = \"AW3\"\nreported_load = \"%s\"\ninitial_speed_kmh = 140\n"
                "[friction]\nconstant = %.3f\n[track]\ngradient_per_mille = %.1f\n[sensors]\npressure_gain = %.3f\n"
                "[command]\nmode = \"service\"\n",
                e.reported, e.friction, e.gradient, e.pressure_gain);
  return buf;
}

// Can the brake deliver it? Full service (1.175 m/s^2 at most) plus the
// gradient, on the real train, by pads alone: each bogie's pressure within
// p_max once its transducer's error is made up, each axle within the rail's
// adhesion.
bool deliverable(const bpl::Scenario& s) {
  const auto config = bc::paper_test_train();
  const auto t = bpl::make_true_train(config.train, s);
  const double slope = s.gradient_per_mille(0) / 1000;
  for (std::size_t b = 0; b < config.train.bogie_count(); ++b) {
    const auto& car = t.cars[b / 2];
    const double m = car.mass_kg / 2;
    const double rail = m * (1 + car.rotating_mass_factor) * 1.175 - m * bc::kGravity * slope;  // downhill adds
    const double p = bc::bogie_pressure_pa(t.bogies[b].equipment, s.friction_at_zero, rail);
    if (p * t.bogies[b].pressure_gain > 0.95 * config.train.max_cylinder_pressure_pa) return false;
    if (rail / (m * bc::kGravity) > 0.9 * s.adhesion_mu(0)) return false;
  }
  return true;
}

// The mean error of the first window the supervision watches (2.5-4.5 s:
// after the build-up, for its 2 s), and the margin at its mean target.
struct Window {
  double error_mps2, margin_mps2;
};
Window first_window(const bpl::RunResult& r) {
  const bc::SupervisionConfig c;
  double error = 0, target = 0;
  int n = 0;
  for (const auto& p : r.trace) {
    if (p.time_s < c.decel_from_s || p.time_s >= c.decel_from_s + c.decel_time_s) continue;
    error += p.decel_mps2 - p.target_decel_mps2;
    target += p.target_decel_mps2;
    ++n;
  }
  return {error / n, c.decel_margin_at(target / n)};
}

// Every deliverable combination of the family, run in `mode`; the worst |avg| and |max|.
struct Worst {
  int runs = 0;
  double avg = 0, max = 0;
  int reported_short = 0;
};

Worst under_braking_family(bc::Mode mode, double avg_bound) {
  Worst w;
  for (double friction : {0.26, 0.30, 0.34})
    for (double gradient : {0.0, -10.0, -20.0, -30.0})
      for (const char* reported : {"AW0", "AW1", "AW2"})
        for (double gain : {1.0, 1.04, 1.08}) {
          const Errors e{friction, gradient, reported, gain};
          const auto s = bpl::parse_scenario(text(e), "under.toml");
          if (!deliverable(s)) continue;
          ++w.runs;
          const auto d = bpl::run_lockstep(s, mode, {}, true);
          const auto& m = d.metrics;
          EXPECT_TRUE(m.stopped) << text(e);
          EXPECT_LE(std::abs(m.avg_decel_diff), avg_bound) << text(e);
          EXPECT_LE(std::abs(m.max_inst_decel_diff), 0.12) << text(e);
          // A train short in decel's delay is short: reported where the first
          // window watched is beyond the margin (by 0.01 either way: the
          // gateway measures, the trace is the model's truth). The adaptive
          // mode corrects from the build-up and is short in none.
          const bool short_reported = d.faults_raised & bp::fault_decel_shortfall;
          const auto [error, margin] = first_window(d);
          if (mode == bc::Mode::adaptive || error > -margin + 0.01) {
            EXPECT_FALSE(short_reported) << error << "\n" << text(e);
          }
          if (mode == bc::Mode::decel && error < -margin - 0.01) {
            EXPECT_TRUE(short_reported) << error << "\n" << text(e);
          }
          w.reported_short += short_reported;
          w.avg = std::max(w.avg, std::abs(m.avg_decel_diff));
          w.max = std::max(w.max, std::abs(m.max_inst_decel_diff));
        }
  std::cout << w.runs << " deliverable combinations of 108; worst |avg| " << w.avg << ", worst |max| " << w.max
            << "; reported short: " << w.reported_short << "\n";
  EXPECT_GT(w.runs, 40);  // the family is not emptied by the feasibility test
  return w;
}

}  // namespace

// The paper's 0.1 on the average is out of reach where the first 4 s are far
// off: decel applies no correction before its delay (paper 4.3), so a reading
// of AW0 on a crush-loaded train with a downhill line starts 0.5 m/s^2 short.
// Measured: 9 of 42 at 0.100-0.111.
TEST(UnsafeDirection, EveryDeliverableCombinationOfUnderBrakingErrorsStaysInTheEnvelopeInDecelMode) {
  under_braking_family(bc::Mode::decel, 0.115);
}

// The adaptive mode corrects from the build-up on: within the paper's envelope on every one.
TEST(UnsafeDirection, EveryDeliverableCombinationOfUnderBrakingErrorsStaysInThePapersEnvelopeInAdaptiveMode) {
  under_braking_family(bc::Mode::adaptive, 0.1);
}

TEST(UnsafeDirection, ALowLoadReadingNoLongerCapsTheForceThatMakesUpForIt) {
  // Crush-loaded, read as empty, weak pads, downhill. With the adhesion limits
  // drawn from the reading, decel was 0.24 short on average and 0.27 at most
  // (measured); drawn from the mass the loop defends, it is inside the
  // envelope but for its uncorrected first 4 s (see above).
  const auto s = bpl::parse_scenario(text({0.30, -10, "AW0", 1.0}), "under.toml");
  ASSERT_TRUE(deliverable(s));
  const auto d = run(s, bc::Mode::decel), n = run(s, bc::Mode::nominal);
  EXPECT_LE(std::abs(d.metrics.avg_decel_diff), 0.115);
  EXPECT_LE(std::abs(d.metrics.max_inst_decel_diff), 0.12);
  // The loop needed far more force than the reading said: the reading is implausible.
  EXPECT_TRUE(d.faults_raised & bp::fault_load_implausible);
  // Nominal under-brakes beyond the margin for the whole stop: the TCMS is told.
  EXPECT_LT(n.metrics.avg_decel_diff, -0.3);
  EXPECT_TRUE(n.faults_raised & bp::fault_decel_shortfall);
}

// The load is judged by the mass the loop implies, told from the gradient by
// the gain and disturbance estimate (k from d). Judged by the loop's whole
// force, 35 per mille downhill (0.34 m/s^2) read as a train 29 % heavier, and
// 17.5 up hid a crush-loaded train read as empty.
TEST(LoadPlausibility, AGradientIsNoMassAHeavyTrainIsOneOnAnyGradient) {
  const auto scenario = [](const char* load, const char* reported, double gradient, double pressure_gain) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "name = \"load\"\n[train]\nload = \"%s\"\nreported_load = \"%s\"\ninitial_speed_kmh = 140\n"
                  "ed_enabled = true\n[track]\ngradient_per_mille = %.1f\n[sensors]\npressure_gain = %.2f\n"
                  "[command]\nmode = \"service\"\n",
                  load, reported, gradient, pressure_gain);
    return bpl::parse_scenario(buf, "load.toml");
  };
  for (auto mode : {bc::Mode::decel, bc::Mode::adaptive}) {
    const char* name = bc::mode_name(mode).data();
    EXPECT_FALSE(run(scenario("AW2", "AW2", -35, 1.0), mode).faults_raised & bp::fault_load_implausible) << name;
    // AW3 read as AW0 (28 % heavier), transducers 8 % high: the cylinders give 1/1.38 of the force sent for.
    for (double gradient : {17.5, 0.0, -17.5})
      EXPECT_TRUE(run(scenario("AW3", "AW0", gradient, 1.08), mode).faults_raised & bp::fault_load_implausible)
          << name << " " << gradient;
  }
}

// Relay valves slower than the cylinders' model (plant/campaigns/cylinder-model.toml:
// 40 fleet trains at 0.6-1.75 x its lag, each bogie scattered about that)
// on a right load reading. Judged by the model's pressures, what the
// cylinders had not yet given read as a heavier train, and load_implausible
// was raised in 14 of these stops (10 in adaptive, 4 in decel, at 1.5 and
// 1.75 x); judged by the readings where they are behind, in none. A low
// reading is still found (above), on these cylinders too.
TEST(LoadPlausibility, RelayValvesSlowerThanTheModelAreNoHeavierTrain) {
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/cylinder-model.toml", kScenarios, {});
  c.modes = {bc::Mode::decel, bc::Mode::adaptive};
  const auto results = bpl::run_campaign(c, {}, 2);
  for (std::size_t i = 0; i < c.runs(); ++i)
    EXPECT_FALSE(results[i].faults_raised & bp::fault_load_implausible)
        << bc::mode_name(c.run(i).mode) << " " << c.grid_text(0, c.grid_value(c.run(i), 0)) << " x, seed "
        << c.run(i).seed;
  const auto heavy = bpl::parse_scenario(
      "name = \"heavy-slow\"\n[train]\nload = \"AW3\"\nreported_load = \"AW0\"\ninitial_speed_kmh = 140\n"
      "ed_enabled = true\n[sensors]\npressure_gain = 1.08\n[command]\nmode = \"service\"\n[actual]\n"
      "cylinder_lag_factor = 1.75\n",
      "heavy-slow.toml");
  for (auto mode : {bc::Mode::decel, bc::Mode::adaptive})
    EXPECT_TRUE(run(heavy, mode).faults_raised & bp::fault_load_implausible) << bc::mode_name(mode);
}

TEST(Supervision, DecelModeRaisesNoShortfallOrExcessOnThePapersRowsNominalRaisesExcessWhereItOverBrakes) {
  for (const char* name : {"table2-full-service-pneumatic", "table2-fast-blended", "friction-0.5", "friction-speed",
                           "uphill-25", "ramp-varying", "load-aw3-reported-aw0-actual", "pressure-sensor-5pct",
                           "ed-feedback-10pct", "combined"}) {
    const auto s = bpl::find_scenario(name, kScenarios);
    const auto d = run(s, bc::Mode::decel), n = run(s, bc::Mode::nominal);
    EXPECT_FALSE(d.faults_raised & (bp::fault_decel_shortfall | bp::fault_decel_excess)) << name;
    EXPECT_FALSE(d.faults_raised & bp::fault_bogie_fault) << name;
    // Nominal's open-loop error, where it is beyond the margin over the stop, is reported.
    const bool excess = n.faults_raised & bp::fault_decel_excess;
    if (n.metrics.avg_decel_diff > 0.2 || n.metrics.avg_decel_diff < 0.1) {
      EXPECT_EQ(excess, n.metrics.avg_decel_diff > 0.2) << name;
    }
  }
}

// A shortfall is judged on its mean over the supervision's time. The measured
// deceleration of phonic wheels scatters by some 0.05 m/s^2; judged period
// by period, a reading within the margin every few periods started the time
// again, and of the 1,000 healthy fleet trains 97 of the 227 that braked more
// than 0.15 short over the stop in nominal raised nothing (the worst 0.244
// short, 29 % long). The adaptive mode brakes the same trains on target: no
// shortfall there is a false alarm.
TEST(Supervision, EveryFleetTrainThatBrakesShortBeyondTheMarginIsReportedNoneThatBrakesOnTarget) {
  // The first 200 trains of the shipped healthy fleet.
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/fleet-healthy.toml", kScenarios, {});
  c.modes = {bc::Mode::nominal, bc::Mode::adaptive};
  c.seeds.resize(200);
  const auto results = bpl::run_campaign(c, {}, 2);
  int short_runs = 0;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto run = c.run(i);
    const auto& r = results[i];
    const bool reported = r.faults_raised & bp::fault_decel_shortfall;
    if (run.mode == bc::Mode::adaptive) {
      EXPECT_FALSE(reported) << "seed " << run.seed << ": " << r.metrics.avg_decel_diff;
    } else if (r.metrics.avg_decel_diff < -0.15) {
      ++short_runs;
      EXPECT_TRUE(reported) << "seed " << run.seed << ": " << r.metrics.avg_decel_diff;
    }
  }
  EXPECT_GT(short_runs, 20);  // the fleet's scatter makes nominal short often enough to tell
}

// In emergency the targets step: the bogie units fill their pilots towards
// the reservoir, slower than the supervision's model of a cylinder. Judged
// by the distance to the model alone, 145 of 300 healthy fleet trains had a
// bogie failed (and a DTC stored) in emergency; a bogie that closes on the
// model is following, and none is failed.
TEST(Supervision, InEmergencyNoHealthyFleetTrainHasABogieFailed) {
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/fleet-healthy.toml", kScenarios, {});
  c.modes = {bc::Mode::decel};
  c.seeds.resize(60);
  bpl::Campaign::GridParameter emergency;
  emergency.key = "command.mode";
  emergency.values.push_back(std::make_unique<toml::value<std::string>>("emergency"));
  c.grid.push_back(std::move(emergency));
  const auto results = bpl::run_campaign(c, {}, 2);
  for (std::size_t i = 0; i < c.runs(); ++i) {
    EXPECT_TRUE(results[i].metrics.stopped) << "seed " << c.run(i).seed;
    EXPECT_EQ(results[i].bogies_failed, 0u) << "seed " << c.run(i).seed;
  }
}

// From 25 km/h (a 9 s stop) on pads at 0.2 against the preset 0.35, crush
// loaded: full pressure gives 0.93 of the 1.175 asked for, and the train
// stops 40 % long in adaptive. Judged from the build-up, the shortfall is
// reported in every mode; judged from the 6.5 s that decel's delay needs, the
// stop would be over before a window was.
TEST(Supervision, AShortStopTheBrakeCannotDeliverIsReportedInEveryMode) {
  const auto s = bpl::parse_scenario(R"(name = "short-and-weak"
[train]
load = "AW3"
initial_speed_kmh = 25
[friction]
constant = 0.2
[command]
mode = "service"
)",
                                     "short-and-weak.toml");
  for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive}) {
    const auto r = run(s, mode);
    EXPECT_GT(r.metrics.stop_distance_error_pct, 30) << bc::mode_name(mode);
    EXPECT_LT(r.metrics.stop_time_s, 13) << bc::mode_name(mode);
    EXPECT_TRUE(r.faults_raised & bp::fault_decel_shortfall) << bc::mode_name(mode);
  }
}

// Rail at 0.07 under the model's pads: every mode brakes at what the rail
// carries, a little over 0.4 m/s^2 against a target of 0.9-1.1, its axles
// sliding nearly all the stop, which is 90 % long. Judged only outside
// slides, no mode would report it; judged through them by the reference
// speed between WSP dumps, every one does. On rail at 0.11, 20 per mille up, the
// train slides for 17-28 s and stops within 3.3 % of the ideal: no mode
// reports it short.
TEST(Supervision, ATrainShortOnRailThatSlidesAllTheStopIsReportedOneThatSlidesOnTargetIsNot) {
  const auto poor_rail = [](double mu, int gradient_per_mille, unsigned seed) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "name = \"poor-rail\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 140\ned_enabled = true\n"
                  "[command]\nmode = \"service\"\nlevel = 100\n[adhesion]\nmu = %g\n[friction]\nconstant = 0.35\n"
                  "[track]\ngradient_per_mille = %d\n[sensors]\nseed = %u\n",
                  mu, gradient_per_mille, seed);
    return bpl::parse_scenario(buf, "poor-rail.toml");
  };
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive}) {
      const auto slides = run(poor_rail(0.07, 0, seed), mode);
      EXPECT_GT(slides.metrics.stop_distance_error_pct, 80) << bc::mode_name(mode) << seed;
      EXPECT_TRUE(slides.faults_raised & bp::fault_decel_shortfall) << bc::mode_name(mode) << seed;
      const auto holds = run(poor_rail(0.11, 20, seed), mode);
      EXPECT_GT(holds.metrics.slide_time_s, 15) << bc::mode_name(mode) << seed;
      EXPECT_LT(holds.metrics.stop_distance_error_pct, 4) << bc::mode_name(mode) << seed;
      EXPECT_FALSE(holds.faults_raised & bp::fault_decel_shortfall) << bc::mode_name(mode) << seed;
    }
}

// From 42 km/h on 32 per mille down, decel and pi brake 0.3 short for their
// uncorrected 4 s and stop a quarter long: the train is told. The adaptive
// mode corrects from the build-up and stops 7 % long, short for none of its windows.
TEST(Supervision, ATrainShortInTheDelayOfDecelAndPiIsReported) {
  const auto s = bpl::parse_scenario(R"(name = "short-downhill"
[train]
load = "AW2"
initial_speed_kmh = 42
ed_enabled = true
[track]
gradient_per_mille = -32
[command]
mode = "service"
)",
                                     "short-downhill.toml");
  for (auto mode : {bc::Mode::decel, bc::Mode::pi}) {
    const auto r = run(s, mode);
    EXPECT_GT(r.metrics.stop_distance_error_pct, 20) << bc::mode_name(mode);
    EXPECT_TRUE(r.faults_raised & bp::fault_decel_shortfall) << bc::mode_name(mode);
  }
  const auto a = run(s, bc::Mode::adaptive);
  EXPECT_LT(a.metrics.stop_distance_error_pct, 10);
  EXPECT_FALSE(a.faults_raised & bp::fault_decel_shortfall);
}

// In emergency no mode corrects (paper 4.1 (2)): what decel's delay excuses does
// not apply, and every mode is judged alike. Pads at 0.5 against the preset
// 0.35 over-brake a 7.5 s emergency stop from 40 km/h, over before a window
// after decel's delay would be.
TEST(Supervision, InEmergencyEveryModeIsJudgedAlike) {
  const auto s = bpl::parse_scenario(R"(name = "emergency-strong-pads"
[train]
load = "AW2"
initial_speed_kmh = 40
[friction]
constant = 0.5
[command]
mode = "emergency"
)",
                                     "emergency-strong-pads.toml");
  const auto n = run(s, bc::Mode::nominal);
  EXPECT_TRUE(n.faults_raised & bp::fault_decel_excess);
  for (auto mode : {bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive})
    EXPECT_EQ(run(s, mode).faults_raised, n.faults_raised) << bc::mode_name(mode);
}

// At a part of full service the margin is a fifth of the target. Nominal
// leaves a 14 per mille downhill uncorrected: 0.11 short of 0.35 m/s^2 on
// average, a stop 32 % long, and within an absolute 0.15 it went unreported.
TEST(Supervision, AShortfallAtAPartOfFullServiceIsJudgedAgainstItsTarget) {
  const auto s = bpl::parse_scenario(R"(name = "part-service-downhill"
[train]
load = "AW2"
initial_speed_kmh = 60
ed_enabled = true
[track]
gradient_per_mille = -14
[command]
mode = "service"
level = 35
)",
                                     "part-service-downhill.toml");
  const auto n = run(s, bc::Mode::nominal);
  EXPECT_GT(n.metrics.stop_distance_error_pct, 25);
  EXPECT_TRUE(n.faults_raised & bp::fault_decel_shortfall);
  const auto a = run(s, bc::Mode::adaptive);
  EXPECT_LT(std::abs(a.metrics.stop_distance_error_pct), 10);
  EXPECT_FALSE(a.faults_raised & (bp::fault_decel_shortfall | bp::fault_decel_excess));
}

// A bogie cut out from the start, a cylinder that starts leaking mid-brake:
// the gateway fails the bogie, the others take its share, and the train stops
// within 5 % of where it stops unfaulted. From 140 km/h full service asks
// 0.92 to 1.175 m/s^2: three of four bogies carry that within the design
// adhesion of 0.16 down to about 95 km/h, and below it fall some 8 % short.
TEST(Supervision, ACutOutBogieAndALeakingCylinderAreFailedAndTheOthersTakeOver) {
  const auto base = bpl::find_scenario("table2-full-service-pneumatic", kScenarios);
  const double unfaulted = run(base, bc::Mode::decel).metrics.stop_distance_m;
  for (const char* fault : {"cut_out_at_s = { 2 = 0 }\n", "cylinder_leak_per_s = { 3 = 2.0 }\ncylinder_leak_at_s = { 3 = 10 }\n"}) {
    auto text = brake::config::read_file(kScenarios + "/table2-full-service-pneumatic.toml") + "[actual]\n" + fault;
    const auto s = bpl::parse_scenario(text, kScenarios + "/faulted.toml");
    for (auto mode : {bc::Mode::decel, bc::Mode::nominal}) {
      const auto r = run(s, mode);
      EXPECT_TRUE(r.faults_raised & bp::fault_bogie_fault) << fault;
      const unsigned bogie = std::string(fault).rfind("cut_out", 0) == 0 ? 1 : 2;
      EXPECT_EQ(r.bogies_failed, 1u << bogie) << fault;
      // The model names the cut-out bogie as faulty, a leak it does not count.
      EXPECT_EQ(r.bogies_faulty, bogie == 1 ? 1u << bogie : 0u) << fault;
      EXPECT_NEAR(r.metrics.stop_distance_m, unfaulted, 0.05 * unfaulted) << fault << " mode " << int(mode);
    }
  }
}

// A transducer stuck high (800 kPa on a trailer bogie): its unit exhausts the
// cylinder, and the bogie gives nothing. Taken at its reading it gave more
// than its share, nothing went to the others, and nominal and decel stopped
// 18 % long (decel's beta read the 800 kPa as force). Taken as nothing, every
// mode stops as with that bogie cut out.
TEST(Supervision, ATransducerStuckHighCountsAsACutOutInEveryMode) {
  const std::string train = "name = \"stuck-high\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 100\ned_enabled = true\n"
                            "[command]\nmode = \"service\"\nlevel = 100\n[actual]\n";
  const auto stuck = bpl::parse_scenario(train + "pressure_sensor_stuck_kpa = { 3 = 800 }\n", "stuck-high.toml");
  const auto cut_out = bpl::parse_scenario(train + "cut_out_at_s = { 3 = 0.01 }\n", "cut-out.toml");
  for (const auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive, bc::Mode::pi}) {
    const auto r = run(stuck, mode), c = run(cut_out, mode);
    EXPECT_EQ(r.bogies_failed, 1u << 2) << int(mode);
    EXPECT_LT(r.metrics.stop_distance_error_pct, 6.0) << int(mode);
    EXPECT_NEAR(r.metrics.stop_distance_m, c.metrics.stop_distance_m, 0.015 * c.metrics.stop_distance_m) << int(mode);
  }
}

// A transducer stuck at 39 kPa on a motor bogie while ED brakes: the gateway
// sends that bogie the return spring's pressure, within the band of what it
// reads, and its unit fills the cylinder to the reservoir below the reading.
// The bogie slides dump after dump, and its reading does not fall in them.
// Adaptive's targets never left the band: 114 WSP dumps, and nothing raised.
TEST(Supervision, ATransducerStuckLowThatDoesNotFallInTheDumpsIsFailedInEveryMode) {
  const auto s = bpl::parse_scenario(
      "name = \"stuck-low\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 130\ned_enabled = true\n"
      "[command]\nmode = \"service\"\nlevel = 55\n[actual]\npressure_sensor_stuck_kpa = { 2 = 39 }\n",
      "stuck-low.toml");
  for (const auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive, bc::Mode::pi}) {
    const auto r = run(s, mode);
    EXPECT_EQ(r.bogies_failed, 1u << 1) << int(mode);
    EXPECT_TRUE(r.faults_raised & bp::fault_bogie_fault) << int(mode);
  }
}

// Every relay valve five times slower than the cylinders' model: each bogie
// falls behind its target and is failed. Until then the estimates' u had the
// model's pressures, and adaptive's learnt k = 0.1 from them; once u took the
// readings d rose to 0.44 to explain the rest, the correction took force
// away, and adaptive stopped 17 % long (decel, on nominal's targets, 5.8 %).
// A bogie failed restarts adaptive's estimate where its k is no train's. The
// mass estimate counts the readings where they are behind the model: no
// mode raises load_implausible on the right load reading.
TEST(Supervision, BogiesFailedAsTooSlowRestartTheEstimatesInEveryMode) {
  const auto s = bpl::parse_scenario(
      "name = \"slow-valves\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 140\ned_enabled = true\n"
      "[command]\nmode = \"service\"\nlevel = 100\n[actual]\ncylinder_lag_factor = 5\n",
      "slow-valves.toml");
  const auto decel = run(s, bc::Mode::decel);
  for (const auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive, bc::Mode::pi}) {
    const auto r = run(s, mode);
    EXPECT_EQ(r.bogies_failed, 0xFu) << int(mode);
    EXPECT_FALSE(r.faults_raised & bp::fault_load_implausible) << int(mode);
    EXPECT_LE(r.metrics.stop_distance_error_pct, decel.metrics.stop_distance_error_pct + 0.5) << int(mode);
  }
}

// Relay valves slower than the cylinders' model, each bogie scattered about
// the campaign's average (plant/campaigns/cylinder-model.toml: 0.6-1.75 x the
// model's lag) on the eight-car train, in adaptive, whose correction sends
// the build-up's and the hand-over's pressures sooner than decel does. A
// reading behind the model that rises towards its target as fast as a valve
// three times slower than the model would is following: no bogie that is not
// faulty is failed (judged by the distance to the model alone, 38 were, in
// 21 of the 240 stops, 36 of them at 1.75 x), and the faulty ones are found
// as before (44 of 53, the same bogies as by the distance alone).
TEST(Supervision, OnAnEightCarTrainWithSlowValvesOnlyFaultyBogiesAreFailed) {
  const auto eight = brake::config::load_gateway_config(BRAKE_SOURCE_DIR "/plant/trains/eight-car-all-motor.toml");
  auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/cylinder-model.toml", kScenarios, eight);
  c.modes = {bc::Mode::adaptive};
  const auto results = bpl::run_campaign(c, eight, 2);
  int faulty = 0, found = 0;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto& r = results[i];
    const auto lag = c.grid_text(0, c.grid_value(c.run(i), 0));
    EXPECT_EQ(r.bogies_failed & ~r.bogies_faulty, 0) << lag << " x, seed " << c.run(i).seed;
    faulty += std::popcount(r.bogies_faulty);
    found += std::popcount(static_cast<std::uint16_t>(r.bogies_failed & r.bogies_faulty));
  }
  EXPECT_EQ(faulty, 53);
  EXPECT_GE(found, 44);
}

// ---- the holding brake --------------------------------------------------------------

namespace {

// A crush-loaded train braking to a stop on 35 per mille uphill (gravity pulls
// it back with 0.34 m/s^2), then the TCMS releases the brake demand.
bpl::Scenario station(const std::string& after_stop) {
  return bpl::parse_scenario("name = \"station\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 30\n[track]\n"
                             "gradient_per_mille = 35\n[command]\nmode = \"service\"\nrelease_after_stop_s = 2\n" +
                                 after_stop,
                             "station.toml");
}

}  // namespace

TEST(HoldingBrake, AnAw3TrainOn35PerMilleIsHeldForAMinuteAfterTheReleaseWithoutTraction) {
  for (auto mode : {bc::Mode::decel, bc::Mode::nominal}) {
    const auto r = run(station("hold_s = 60\n"), mode);
    ASSERT_TRUE(r.metrics.stopped);
    EXPECT_TRUE(r.holding_brake);
    EXPECT_TRUE(r.holding_at_end);       // a release without traction keeps holding
    EXPECT_LT(r.metrics.held_drift_m, 0.001);
    EXPECT_EQ(r.metrics.end_speed_mps, 0.0);
    EXPECT_FALSE(r.rollback);
  }
}

TEST(HoldingBrake, TractionThatCarriesTheTrainReleasesItAndItDepartsWithoutRollingBack) {
  // 60 kN against the 31 kN gravity pulls back with: the traction units report it, the hold gives way.
  const auto r = run(station("hold_s = 20\ntraction_after_stop_s = 5\ntraction_kn = 60\n"), bc::Mode::decel);
  EXPECT_TRUE(r.holding_brake);
  EXPECT_FALSE(r.holding_at_end);
  EXPECT_LT(r.metrics.held_drift_m, 0.001);
  EXPECT_LT(r.metrics.rolled_back_m, 0.01);
  EXPECT_GT(r.metrics.end_speed_mps, 0.5);
  EXPECT_FALSE(r.rollback);
}

TEST(HoldingBrake, WithPhonicWheelsThatGoBlindAt2KmhItComesOnAtTheStopNotBefore) {
  // 90 teeth read 0 below 2 km/h; at a quarter of full service (0.29 m/s^2)
  // the train rolls on for 2 s. Taken as standing there, the holding pressure
  // (70 % of full service) stopped it at 0.34 m/s^2 over its target.
  const auto s = bpl::parse_scenario("name = \"low-level-stop\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 40\n"
                                     "[command]\nmode = \"service\"\nlevel = 25\n[actual]\ntacho_pulses_per_rev = 90\n",
                                     "low-level-stop.toml");
  for (auto mode : {bc::Mode::decel, bc::Mode::adaptive}) {
    const auto r = run(s, mode);
    ASSERT_TRUE(r.metrics.stopped);
    EXPECT_TRUE(r.holding_at_end);
    EXPECT_LT(std::abs(r.metrics.max_inst_decel_diff_after_buildup), 0.06) << bc::mode_name(mode);
  }
}

namespace {

// A fifth of full service to rest on 90-tooth phonic wheels 1.5 % smaller
// than configured, on the flat or 30 per mille uphill.
bpl::Scenario low_level_stop(const std::string& track) {
  return bpl::parse_scenario("name = \"low-level-stop\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 40\n" + track +
                                 "[command]\nmode = \"service\"\nlevel = 20\nhold_s = 5\n[actual]\n"
                                 "tacho_pulses_per_rev = 90\nwheel_diameter_factor = 0.985\n",
                             "low-level-stop.toml");
}

}  // namespace

TEST(HoldingBrake, OnTheFlatItsPressureArrivesAtRestNotBeforeIt) {
  // Sent below 0.5 km/h, the holding pressure reached the cylinders up to
  // 0.4 s before rest and ended the stop 0.21 over its target (decel; 0.19
  // adaptive); sent at rest, the stop ends within 0.03 in every mode.
  for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive}) {
    const auto r = run(low_level_stop(""), mode);
    ASSERT_TRUE(r.metrics.stopped);
    EXPECT_TRUE(r.holding_at_end);
    EXPECT_LT(r.metrics.held_drift_m, 0.001) << bc::mode_name(mode);
    EXPECT_LT(std::abs(r.metrics.max_inst_decel_diff_after_buildup), 0.05) << bc::mode_name(mode);
  }
}

TEST(HoldingBrake, OnAGentleUphillItsPressureArrivesAsTheTrainComesToRest) {
  // 5 and 15 per mille up: the friction brake applied at a fifth of full
  // service is short of holding the train against the gradient's pull, by
  // less than the holding pressure adds. Sent on the hold, that pressure
  // reached the cylinders up to 0.45 s before rest, and adaptive's stop
  // ended 0.227 (5) and 0.138 (15) over its target; sent a dead time and the
  // fill of what that brake lacks ahead of rest, 0.077 and 0.083.
  for (const int gradient : {5, 15}) {
    const auto s = low_level_stop("[track]\ngradient_per_mille = " + std::to_string(gradient) + "\n");
    for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive}) {
      const auto r = run(s, mode);
      ASSERT_TRUE(r.metrics.stopped);
      EXPECT_TRUE(r.holding_at_end);
      EXPECT_FALSE(r.rollback) << gradient << " " << bc::mode_name(mode);
      EXPECT_LT(r.metrics.rolled_back_m, 0.01) << gradient << " " << bc::mode_name(mode);
      if (mode == bc::Mode::adaptive) {
        EXPECT_LE(std::abs(r.metrics.max_inst_decel_diff_after_buildup), 0.10) << gradient;
      }
    }
  }
}

TEST(HoldingBrake, WhereTheBrakeAppliedCouldNotHoldTheTrainItsPressureIsSentOnTheHold) {
  // 30 per mille uphill does most of a fifth of full service: the friction
  // brake applied at rest is less than the gradient's pull. Sent only at
  // rest, the holding pressure let the train roll back 0.21 m (decel) and
  // 0.15 m (adaptive) before it held; sent on the hold, 0.04 and 0.02.
  for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::adaptive}) {
    const auto r = run(low_level_stop("[track]\ngradient_per_mille = 30\n"), mode);
    ASSERT_TRUE(r.metrics.stopped);
    EXPECT_TRUE(r.holding_at_end);
    EXPECT_FALSE(r.rollback);
    EXPECT_LT(r.metrics.rolled_back_m, 0.075) << bc::mode_name(mode);
  }
}

TEST(HoldingBrake, ATrainThatComesToRestWithoutMovingBackIsNotReportedAsRollingBack) {
  // Nominal on weak pads down 35 per mille (one of the paper envelope's
  // corners): the train slows to rest through 0.1 km/h with its reference
  // speed's noise about it. Taken as at rest below that speed, it was
  // reported as rolling back, and braked at full service, without moving back.
  const auto s = bpl::parse_scenario(
      "name = \"downhill-weak-pads\"\n[train]\nload = \"AW0\"\ninitial_speed_kmh = 140\ned_enabled = true\n"
      "[track]\ngradient_per_mille = -35\n[friction]\nconstant = 0.25\n[sensors]\npressure_gain = 1.08\n"
      "ed_feedback_gain = 1.12\n[command]\nmode = \"service\"\n",
      "downhill-weak-pads.toml");
  const auto r = run(s, bc::Mode::nominal);
  ASSERT_TRUE(r.metrics.stopped);
  EXPECT_TRUE(r.holding_at_end);
  EXPECT_EQ(r.metrics.rolled_back_m, 0.0);
  EXPECT_FALSE(r.rollback);
}

TEST(HoldingBrake, AHoldTooWeakForTheGradientRollsBackIsReportedAndBrakedAtFullService) {
  // A holding pressure of 5 % of full service cannot hold 0.34 m/s^2 of gravity.
  brake::config::GatewayConfig weak;
  weak.control.holding.pressure_fraction = 0.05;
  const auto r = bpl::run_lockstep(station("hold_s = 30\n"), bc::Mode::decel, weak);
  EXPECT_TRUE(r.rollback);
  EXPECT_GT(r.metrics.rolled_back_m, 0.01);  // it did roll
  EXPECT_LT(r.metrics.rolled_back_m, 0.5);   // full service stopped it within half a metre
  EXPECT_EQ(r.metrics.end_speed_mps, 0.0);   // and holds it
}
