// The scenario's [actual] and [variation] parts: every key reaches the true
// train, defaults leave it the EBCU's model, errors name file, line and key,
// and the faults, transducers and wheels behave as the physics says.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "brake/control/brake_force.hpp"
#include "brake/plant/pulse_speed_sensor.hpp"
#include "brake/plant/scenario.hpp"
#include "brake/plant/train_model.hpp"
#include "brake/plant/true_train.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

const bc::TrainConfig& paper() {
  static const auto config = bc::paper_test_train();
  return config.train;
}

bpl::Scenario scenario(const std::string& extra, const std::string& file = "t.toml") {
  return bpl::parse_scenario("name = \"t\"\n" + extra, file);
}

std::string error_of(const std::string& text) {
  try {
    const auto s = bpl::parse_scenario(text, "bad.toml");
    bpl::make_true_train(paper(), s);
  } catch (const bpl::ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

// Where each [actual] key lands in the true train, for the element of index 1.
using Field = std::function<double(const bpl::TrueTrain&)>;
const std::map<std::string, Field>& fields() {
  static const std::map<std::string, Field> f = {
      {"tare_mass_factor", [](const bpl::TrueTrain& t) { return t.cars[1].mass_kg; }},
      {"load", [](const bpl::TrueTrain& t) { return t.cars[1].mass_kg; }},
      {"rotating_mass_factor", [](const bpl::TrueTrain& t) { return t.cars[1].rotating_mass_factor; }},
      {"cylinder_area_factor", [](const bpl::TrueTrain& t) { return t.bogies[1].equipment.cylinder_area_m2; }},
      {"spring_force_factor", [](const bpl::TrueTrain& t) { return t.bogies[1].equipment.spring_force_n; }},
      {"efficiency_factor", [](const bpl::TrueTrain& t) { return t.bogies[1].equipment.efficiency; }},
      {"friction_factor", [](const bpl::TrueTrain& t) { return t.bogies[1].friction_factor; }},
      {"cylinder_lag_factor", [](const bpl::TrueTrain& t) { return t.bogies[1].cylinder.cylinder_tau_s; }},
      {"cylinder_leak_per_s", [](const bpl::TrueTrain& t) { return t.bogies[1].leak_per_s; }},
      {"cylinder_leak_at_s", [](const bpl::TrueTrain& t) { return t.bogies[1].leak_at_s; }},
      {"cut_out_at_s", [](const bpl::TrueTrain& t) { return t.bogies[1].cut_out_at_s; }},
      {"pressure_sensor_gain", [](const bpl::TrueTrain& t) { return t.bogies[1].pressure_gain; }},
      {"pressure_sensor_offset_kpa", [](const bpl::TrueTrain& t) { return t.bogies[1].pressure_offset_pa; }},
      {"pressure_sensor_stuck_kpa", [](const bpl::TrueTrain& t) { return t.bogies[1].pressure_stuck_pa; }},
      {"load_sensor_error", [](const bpl::TrueTrain& t) { return t.bogies[1].reported_load; }},
      {"wheel_diameter_factor", [](const bpl::TrueTrain& t) { return t.axles[1].wheel_diameter_factor; }},
      {"tacho_pulses_per_rev", [](const bpl::TrueTrain& t) { return double(t.axles[1].tacho_pulses_per_rev); }},
      {"tacho_timeout_ms", [](const bpl::TrueTrain& t) { return t.axles[1].tacho_timeout_s; }},
      {"ed_feedback_gain", [](const bpl::TrueTrain& t) { return t.cars[1].ed_feedback_gain; }},
      {"ed_available_noise_kn", [](const bpl::TrueTrain& t) { return t.cars[1].ed_available_noise_n; }},
      {"ed_trip_at_s", [](const bpl::TrueTrain& t) { return t.cars[1].ed_trip_at_s; }},
  };
  return f;
}

// A value inside the key's range and away from its default.
double probe(const bpl::DeviationKey& k) { return k.lo + 0.37 * (k.hi - k.lo); }

std::size_t elements(bpl::Scope scope) { return scope == bpl::Scope::car ? 2 : scope == bpl::Scope::bogie ? 4 : 8; }

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

TEST(TrueTrain, WithoutDeviationsIsTheConfiguredTrain) {
  const auto t = bpl::make_true_train(paper(), scenario("[train]\nload = \"AW2\"\n"));
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_DOUBLE_EQ(t.cars[c].mass_kg, paper().cars[c].tare_mass_kg + 2.0 / 3 * paper().cars[c].aw3_payload_kg);
    EXPECT_EQ(t.cars[c].rotating_mass_factor, paper().cars[c].rotating_mass_factor);
  }
  for (std::size_t b = 0; b < 4; ++b) {
    EXPECT_EQ(t.bogies[b].equipment.cylinder_area_m2, paper().brake.cylinder_area_m2);
    EXPECT_EQ(t.bogies[b].equipment.spring_force_n, paper().brake.spring_force_n);
    EXPECT_EQ(t.bogies[b].equipment.efficiency, paper().brake.efficiency);
    EXPECT_EQ(t.bogies[b].friction_factor, 1.0);
    EXPECT_EQ(t.bogies[b].cut_out_at_s, bpl::kNeverS);
    EXPECT_TRUE(std::isnan(t.bogies[b].pressure_stuck_pa));
    EXPECT_DOUBLE_EQ(t.bogies[b].reported_load, 2.0 / 3);  // each air spring reads its car's load
  }
  for (std::size_t a = 0; a < 8; ++a) EXPECT_EQ(t.axles[a].tacho_pulses_per_rev, 0);
}

// Every key of the schema, as one value for all, a list and { n = value }, moves its field.
TEST(TrueTrain, EveryActualKeyReachesItsElementInEveryForm) {
  const auto base = bpl::make_true_train(paper(), scenario(""));
  ASSERT_EQ(fields().size(), bpl::kDeviations);
  for (const auto& key : bpl::kDeviationKeys) {
    const std::string name(key.name);
    ASSERT_TRUE(fields().count(name)) << name;
    const auto& field = fields().at(name);
    const double v = probe(key);
    std::string list = "[";
    for (std::size_t i = 0; i < elements(key.scope); ++i) list += (i ? ", " : "") + std::to_string(i == 1 ? v : probe(key));
    list += "]";
    for (const auto& form : {std::to_string(v), list, "{ 2 = " + std::to_string(v) + " }"}) {
      const auto t = bpl::make_true_train(paper(), scenario("[actual]\n" + name + " = " + form + "\n"));
      EXPECT_FALSE(same(field(t), field(base))) << name << " = " << form;
    }
    // { 2 = v } names the second element only: the first stays as the model.
    const auto sparse = bpl::make_true_train(paper(), scenario("[actual]\n" + name + " = { 2 = " + std::to_string(v) + " }\n"));
    if (key.scope == bpl::Scope::car) {
      EXPECT_EQ(sparse.cars[0].mass_kg, base.cars[0].mass_kg) << name;
    } else if (key.scope == bpl::Scope::bogie) {
      EXPECT_EQ(sparse.bogies[0].friction_factor, base.bogies[0].friction_factor) << name;
    }
  }
}

TEST(TrueTrain, ErrorsNameFileLineAndKey) {
  for (const auto& key : bpl::kDeviationKeys) {
    const std::string name(key.name);
    const std::string prefix = "bad.toml:3: actual." + name + ": ";
    EXPECT_EQ(error_of("name = \"x\"\n[actual]\n" + name + " = " + std::to_string(key.hi + 1) + "\n"),
              prefix + "must be between " + brake::config::format_number(key.lo) + " and " +
                  brake::config::format_number(key.hi))
        << name;
    EXPECT_EQ(error_of("name = \"x\"\n[actual]\n" + name + " = \"much\"\n"),
              prefix + "expected a number, a list of numbers or { n = number, ... }")
        << name;
    // Three values for two cars, four bogies or eight axles.
    const auto n = std::to_string(elements(key.scope));
    const std::string what = key.scope == bpl::Scope::car ? "car" : key.scope == bpl::Scope::bogie ? "bogie" : "axle";
    const auto v = std::to_string(probe(key));
    EXPECT_EQ(error_of("name = \"x\"\n[actual]\n" + name + " = [" + v + ", " + v + ", " + v + "]\n"),
              prefix + "3 values for a train of " + n + " " + what + "s (give one value, one per " + what +
                  ", or { n = value, ... })")
        << name;
    EXPECT_EQ(error_of("name = \"x\"\n[actual]\n" + name + " = { 9 = " + v + " }\n"),
              prefix + "names " + what + " 9 for a train of " + n + " " + what + "s (give one value, one per " + what +
                  ", or { n = value, ... })")
        << name;
    EXPECT_EQ(error_of("name = \"x\"\n[actual]\n" + name + " = { 0 = " + v + " }\n"),
              "bad.toml:3: actual." + name + ".0: expected an element number from 1 (the cab end)")
        << name;
    if (key.scatter == bpl::Scatter::none) {
      EXPECT_EQ(error_of("name = \"x\"\n[variation]\n" + name + " = 0.1\n"),
                "bad.toml:3: variation." + name + ": unknown key");
    } else {
      EXPECT_EQ(error_of("name = \"x\"\n[variation]\n" + name + " = " + std::to_string(key.scatter_hi * 2) + "\n"),
                "bad.toml:3: variation." + name + ": must be between 0 and " +
                    brake::config::format_number(key.scatter_hi))
          << name;
    }
  }
  EXPECT_EQ(error_of("name = \"x\"\n[actual]\nwheel_radius = 0.4\n"), "bad.toml:3: actual.wheel_radius: unknown key");
  EXPECT_EQ(error_of("name = \"x\"\n[actual]\nfriction_factor = []\n"), "bad.toml:3: actual.friction_factor: an empty list");
}

TEST(TrueTrain, VariationIsOneTrainPerSeedWithTheGivenScatterAndStreamsOfTheirOwn) {
  const std::string fleet = "[variation]\nfriction_factor = 0.1\nload = 0.2\n";
  auto train = [&](unsigned seed, const std::string& text) {
    auto s = scenario(text);
    s.seed = seed;
    return bpl::make_true_train(paper(), s);
  };
  EXPECT_EQ(train(7, fleet).bogies[2].friction_factor, train(7, fleet).bogies[2].friction_factor);
  EXPECT_NE(train(7, fleet).bogies[2].friction_factor, train(8, fleet).bogies[2].friction_factor);
  // Adding a scatter of another key does not change this key's draws.
  EXPECT_EQ(train(7, fleet).bogies[2].friction_factor,
            train(7, fleet + "spring_force_factor = 0.3\n").bogies[2].friction_factor);
  // Over 2,000 trains of four bogies: mean 1, standard deviation 0.1.
  std::vector<double> f;
  for (unsigned seed = 1; seed <= 2000; ++seed)
    for (std::size_t b = 0; b < 4; ++b) f.push_back(train(seed, fleet).bogies[b].friction_factor);
  const auto n = static_cast<double>(f.size());
  const double mean = std::accumulate(f.begin(), f.end(), 0.0) / n;
  double var = 0;
  for (double x : f) var += (x - mean) * (x - mean);
  EXPECT_NEAR(mean, 1.0, 0.005);
  EXPECT_NEAR(std::sqrt(var / n), 0.1, 0.004);
  // A fault by chance: about its probability of the bogies, starting within the first 20 s.
  int cut = 0;
  for (unsigned seed = 1; seed <= 2000; ++seed)
    for (std::size_t b = 0; b < 4; ++b) {
      const double at = train(seed, "[variation]\ncut_out_at_s = 0.05\n").bogies[b].cut_out_at_s;
      if (at == bpl::kNeverS) continue;
      ++cut;
      EXPECT_GE(at, 0);
      EXPECT_LT(at, bpl::kVariationFaultWindowS);
    }
  EXPECT_NEAR(cut / 8000.0, 0.05, 0.008);
  // Draws stay in the key's range.
  for (unsigned seed = 1; seed <= 200; ++seed)
    EXPECT_LE(train(seed, "[actual]\nwheel_diameter_factor = 1.0\n[variation]\nwheel_diameter_factor = 0.03\n")
                  .axles[3].wheel_diameter_factor,
              1.02);
}

TEST(Scenario, NamesItsTrainRelativeToItself) {
  const auto s = bpl::parse_scenario("name = \"x\"\n[train]\nconfig = \"../trains/eight-car-all-motor.toml\"\n",
                                     BRAKE_SOURCE_DIR "/plant/scenarios/x.toml");
  ASSERT_TRUE(s.train);
  EXPECT_EQ(s.train->control.train.car_count, 8u);
  EXPECT_EQ(&bpl::train_of(s, brake::config::GatewayConfig{}), s.train.get());
  EXPECT_EQ(error_of("name = \"x\"\n[train]\nconfig = \"nowhere.toml\"\n"),
            "bad.toml:3: train.config: nowhere.toml: cannot open");
}

TEST(Scenario, AGradientMayBeOneNumberForTheWholeLine) {
  const auto s = scenario("[track]\ngradient_per_mille = -12.5\n");
  EXPECT_EQ(s.gradient_per_mille(0), -12.5);
  EXPECT_EQ(s.gradient_per_mille(5000), -12.5);
}

// ---- the faults, transducers and wheels in the model --------------------------

namespace {

// `seconds` of the model at fresh targets of `target_pa` on every bogie, no ED.
bpl::TrainModel hold(const bpl::Scenario& s, double target_pa, double seconds) {
  bpl::TrainModel model(paper(), s);
  bpl::Targets t;
  t.fresh = true;
  t.pressure_pa.fill(target_pa);
  for (int k = 0; k < seconds / bpl::TrainModel::kStep; ++k) model.step(t);
  return model;
}

}  // namespace

TEST(TrueTrain, ACutOutBogieStaysEmptyAndOneCutOutMidBrakeKeepsWhatItHad) {
  const auto m = hold(scenario("[actual]\ncut_out_at_s = { 2 = 0 }\n"), 300e3, 4);
  EXPECT_LT(m.cylinder_pressure_pa(1), 1e3);
  EXPECT_NEAR(m.cylinder_pressure_pa(0), 300e3, 12e3);
  // Cut out at 0.15 s, while its pilot fills: it keeps what it had (about 110 kPa), well below the target.
  const auto late = hold(scenario("[actual]\ncut_out_at_s = { 2 = 0.15 }\n"), 300e3, 4);
  EXPECT_GT(late.cylinder_pressure_pa(1), 20e3);
  EXPECT_LT(late.cylinder_pressure_pa(1), 250e3);
}

TEST(TrueTrain, ALeakingCylinderSettlesBelowItsTargetByTheLeakOverTheRelayValvesLag) {
  // dp/dt = (pilot - p) / tau - leak * p: p = pilot / (1 + leak * tau).
  const double leak = 0.5, tau = bpl::CylinderParams{}.cylinder_tau_s;
  const auto m = hold(scenario("[actual]\ncylinder_leak_per_s = { 3 = 0.5 }\n"), 400e3, 6);
  EXPECT_NEAR(m.cylinder_pressure_pa(2), 400e3 / (1 + leak * tau), 12e3);
  EXPECT_NEAR(m.cylinder_pressure_pa(0), 400e3, 12e3);
  // From 3 s only: full before, lower after.
  const auto late = hold(scenario("[actual]\ncylinder_leak_per_s = 0.5\ncylinder_leak_at_s = 3\n"), 400e3, 2.9);
  EXPECT_NEAR(late.cylinder_pressure_pa(2), 400e3, 12e3);
}

TEST(TrueTrain, ATransducerWithItsOwnErrorsMisleadsItsBogieUnitAndItsReport) {
  const auto m = hold(scenario("[actual]\npressure_sensor_gain = { 1 = 1.1 }\npressure_sensor_offset_kpa = { 2 = -20 }\n"
                               "pressure_sensor_stuck_kpa = { 3 = 250 }\n"),
                      300e3, 5);
  // The bogie unit holds its reading at the target: the real pressure is off by the error.
  EXPECT_NEAR(m.cylinder_pressure_pa(0), 300e3 / 1.1, 12e3);
  EXPECT_NEAR(m.cylinder_pressure_pa(1), 320e3, 12e3);
  EXPECT_EQ(m.bogie_readings()[2].cylinder_pressure_pa, 250e3);
  EXPECT_NEAR(m.bogie_readings()[0].cylinder_pressure_pa, 300e3, 12e3);
}

TEST(TrueTrain, AWornWheelReadsFastByItsDiameterAndMassesFollowTheCars) {
  auto s = scenario("[train]\ninitial_speed_kmh = 100\n[actual]\nwheel_diameter_factor = { 3 = 0.97 }\n");
  const auto m = hold(s, 0, 0.02);
  const double v = m.speed_mps();
  EXPECT_NEAR(m.bogie_readings()[1].axle_speed_mps[0], v / 0.97, 0.02);
  EXPECT_NEAR(m.bogie_readings()[1].axle_speed_mps[1], v, 0.02);
  // One car 10 % heavier: the same brake force gives less deceleration.
  const auto light = hold(scenario("[friction]\nconstant = 0.35\n"), 300e3, 4);
  const auto heavy = hold(scenario("[friction]\nconstant = 0.35\n[actual]\ntare_mass_factor = 1.1\n"), 300e3, 4);
  const double ratio = (light.true_train().cars[0].mass_kg + light.true_train().cars[1].mass_kg) /
                       (heavy.true_train().cars[0].mass_kg + heavy.true_train().cars[1].mass_kg);
  EXPECT_NEAR(heavy.decel_mps2() / light.decel_mps2(), ratio, 0.02);
}

TEST(TrueTrain, AnEdTripSaysSoAndItsForceFades) {
  auto s = scenario("[train]\ned_enabled = true\ninitial_speed_kmh = 60\n[actual]\ned_trip_at_s = 1.0\n");
  bpl::TrainModel model(paper(), s);
  bpl::Targets t;
  t.fresh = true;
  t.ed_request_n[0] = 50e3;
  for (int k = 0; k < 900; ++k) model.step(t);
  EXPECT_FALSE(model.ed_readings()[0].fault);
  EXPECT_GT(model.ed_readings()[0].achieved_n, 40e3);
  for (int k = 0; k < 1100; ++k) model.step(t);
  EXPECT_TRUE(model.ed_readings()[0].fault);
  EXPECT_EQ(model.ed_readings()[0].available_n, 0);
  EXPECT_LT(model.ed_readings()[0].achieved_n, 2e3);
}

// ---- the phonic wheel -----------------------------------------------------------

TEST(PulseSpeedSensor, ReadsTheSpeedAtSpeedAndDropsOutBelowOnePitchPerTimeout) {
  // 90 teeth on an 0.84 m wheel: a pitch of 29.3 mm; 50 ms without a pulse below 0.59 m/s (2.1 km/h).
  for (double v : {30.0, 10.0, 2.0, 0.8, 0.3}) {
    bpl::PulseSpeedSensor sensor(90, 0.84, 0.84, 0.05, v, 3);
    double t = 0, reading = 0, worst = 0;
    for (int sample = 0; sample < 100; ++sample) {
      for (int k = 0; k < 10; ++k) sensor.advance(v * 0.001, t += 0.001, 0.001);
      reading = sensor.read(t);
      if (sample >= 20) worst = std::max(worst, std::abs(reading - v));
    }
    if (v >= 2.0) {
      EXPECT_LT(worst, 0.04 * v) << v;  // uneven teeth over the edges of one window
    } else if (v < 0.586) {
      EXPECT_EQ(reading, 0) << v;       // no pulse for 50 ms: nothing
    } else {
      EXPECT_LT(worst, 0.5 * v) << v;   // one or no edge a window: coarse
    }
  }
  // Worn 3 %, converted with the nominal wheel: reads 1/0.97 fast.
  bpl::PulseSpeedSensor worn(90, 0.84, 0.84 * 0.97, 0.05, 20, 3);
  double t = 0, reading = 0;
  for (int sample = 0; sample < 50; ++sample) {
    for (int k = 0; k < 10; ++k) worn.advance(20 * 0.001, t += 0.001, 0.001);
    reading = worn.read(t);
  }
  EXPECT_NEAR(reading, 20 / 0.97, 0.3);
}
