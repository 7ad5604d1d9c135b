#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "brake/plant/brake_cylinder.hpp"
#include "brake/plant/gaussian_noise.hpp"
#include "brake/plant/scenario.hpp"
#include "brake/plant/train_model.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

bpl::Scenario coasting(double speed_kmh, const char* gradient = "") {
  std::string text = "name = \"t\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = " + std::to_string(speed_kmh) +
                     "\n[command]\nmode = \"service\"\nlevel = 0\n";
  if (*gradient) text += std::string("[track]\ngradient_per_mille = ") + gradient + "\n";
  return bpl::parse_scenario(text, "test.toml");
}

double equivalent_over_static(const bc::TrainConfig& t) {
  double s = 0, e = 0;
  for (std::size_t c = 0; c < t.car_count; ++c) {
    const double m = t.cars[c].tare_mass_kg + t.cars[c].aw3_payload_kg;
    s += m;
    e += m * (1 + t.cars[c].rotating_mass_factor);
  }
  return e / s;
}

}  // namespace

TEST(TrainModel, FreeCoastingOnTheFlatFollowsDavisResistance) {
  const auto config = bc::paper_test_train();
  bpl::TrainModel train(config.train, coasting(100));
  bpl::Targets none;
  none.fresh = true;
  train.step(none);
  const double v = 100.0;  // km/h
  const double per_kn = 1.5 + 0.01 * v + 0.00012 * v * v;
  const double expected = bc::kGravity * per_kn / 1000 / equivalent_over_static(config.train);
  EXPECT_NEAR(train.decel_mps2(), expected, 1e-4);
}

// The typical traction unit gives 70 kN; one configured to give more (a
// train with stronger motors) is simulated with them, not capped at the typical.
TEST(TrainModel, ATractionUnitGivesWhatItsConfigurationSaysBlendingMayAskOfIt) {
  const auto typical = bc::paper_test_train();
  auto strong = typical;
  strong.train.ed_capability_per_motor_car = bc::Curve{{3 / 3.6, 0}, {10 / 3.6, 90e3}, {60 / 3.6, 90e3}};
  const auto s = bpl::parse_scenario("name = \"t\"\n[train]\ninitial_speed_kmh = 40\ned_enabled = true\n", "t.toml");
  bpl::Targets t;
  t.fresh = true;
  t.ed_request_n[0] = 100e3;
  for (const auto& [config, expected_n] : {std::pair{typical, 70e3}, std::pair{strong, 90e3}}) {
    bpl::TrainModel train(config.train, s);
    for (int k = 0; k < 1500; ++k) train.step(t);
    EXPECT_NEAR(train.ed_readings()[0].available_n, expected_n, 1.0);
    EXPECT_NEAR(train.ed_readings()[0].achieved_n, expected_n, 2e3);
  }
}

TEST(TrainModel, SteadyDecelerationOnAGradientIsGSinAtanI) {
  const auto config = bc::paper_test_train();
  bpl::TrainModel flat(config.train, coasting(60));
  bpl::TrainModel hill(config.train, coasting(60, "[[0, 25], [9000, 25]]"));
  bpl::Targets none;
  none.fresh = true;
  flat.step(none);
  hill.step(none);
  const double expected = bc::kGravity * std::sin(std::atan(0.025)) / equivalent_over_static(config.train);
  EXPECT_NEAR(hill.decel_mps2() - flat.decel_mps2(), expected, 1e-6);
}

TEST(TrainModel, DistanceIsTheIntegralOfSpeedAndEnergyIsConserved) {
  const auto config = bc::paper_test_train();
  bpl::TrainModel train(config.train, coasting(80, "[[0, 10], [9000, 10]]"));
  bpl::Targets none;
  none.fresh = true;
  const double v0 = train.speed_mps();
  double work_per_mass = 0;  // resistance and gradient work / equivalent mass
  for (int k = 0; k < 20000; ++k) {
    train.step(none);
    work_per_mass += train.decel_mps2() * train.speed_mps() * bpl::TrainModel::kStep;
  }
  const double v1 = train.speed_mps();
  EXPECT_NEAR(0.5 * (v0 * v0 - v1 * v1), work_per_mass, 0.01 * work_per_mass);
  EXPECT_NEAR(train.position_m(), 0.5 * (v0 + v1) * 20.0, 0.01 * train.position_m());  // near-constant decel
}

// The sensor noise is a standard normal: mean 0, variance 1, 4.55 % beyond
// two sigma and 0.27 % beyond three, and the same sequence for the same seed.
TEST(GaussianNoise, IsStandardNormalAndRepeatsPerSeed) {
  constexpr int kSamples = 1'000'000;
  bpl::GaussianNoise noise(7);
  double sum = 0, sum_sq = 0;
  int beyond_2 = 0, beyond_3 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = noise();
    sum += x;
    sum_sq += x * x;
    beyond_2 += std::abs(x) > 2;
    beyond_3 += std::abs(x) > 3;
  }
  EXPECT_NEAR(sum / kSamples, 0, 0.005);  // 5 standard errors
  EXPECT_NEAR(sum_sq / kSamples, 1, 0.007);
  EXPECT_NEAR(static_cast<double>(beyond_2) / kSamples, 0.0455, 0.0011);
  EXPECT_NEAR(static_cast<double>(beyond_3) / kSamples, 0.0027, 0.00026);

  bpl::GaussianNoise a(42), b(42), c(43);
  bool all_equal = true, any_differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a();
    all_equal = all_equal && x == b();
    any_differs = any_differs || x != c();
  }
  EXPECT_TRUE(all_equal);
  EXPECT_TRUE(any_differs);
}

TEST(BrakeCylinder, StepResponseHasItsDeadTimeAndReaches90PercentIn1p5To2s) {
  bpl::BrakeCylinder cylinder;
  const double target = 450e3;
  double first_rise = -1, t90 = -1;
  for (int k = 1; k <= 4000; ++k) {
    cylinder.step(target, cylinder.pilot_pa(), false);
    const double t = k * 0.001;
    if (first_rise < 0 && cylinder.pressure_pa() > 1e3) first_rise = t;
    if (t90 < 0 && cylinder.pressure_pa() >= 0.9 * target) t90 = t;
  }
  EXPECT_GE(first_rise, 0.3);  // nothing before the dead time
  EXPECT_LE(first_rise, 0.4);
  EXPECT_GE(t90, 1.5);
  EXPECT_LE(t90, 2.0);
  // The hold band: it settles within the band and stops switching valves.
  EXPECT_NEAR(cylinder.pressure_pa(), target, 10e3);
  const auto actions = cylinder.valve_actions();
  for (int k = 0; k < 2000; ++k) cylinder.step(target, cylinder.pilot_pa(), false);
  EXPECT_EQ(cylinder.valve_actions(), actions);
  EXPECT_LE(actions, 3u);
}

// What following a slowly moving target costs a bogie unit: its valves act
// 20 ms after it asks, and at 250-450 kPa the pilot moves 9-13 kPa
// meanwhile, about the hold band's 10 kPa: a pulse overshoots into the
// opposite valve's band, often, and that pulse undershoots again. Following
// a ramp of 12 kPa/s the unit acts 22.5 times per 100 kPa; sent in steps
// of 20 kPa, 3.4 times per step. docs/validation.md bounds ramp-varying's
// valve actions by these figures. A unit whose valves act at once, with a
// band of 15 kPa, acts 11.7 times per 100 kPa and once per step.
TEST(BrakeCylinder, FollowingASlowRampCostsAValveActionEveryFewKpa) {
  constexpr double kTransducerNoisePa = 1.5e3;  // the bogie unit's reading, as TrainModel gives it
  constexpr double kTravelHundredsOfKpa = 3.6;  // 180 kPa up and 180 down
  struct Cost {
    unsigned actions = 0, steps = 0;
  };
  auto follow = [&](double step_pa) {
    bpl::GaussianNoise noise(1);
    Cost cost;
    for (const double sign : {1.0, -1.0}) {  // 180 kPa up from 250 kPa, and down from 450 kPa
      bpl::BrakeCylinder cylinder;
      const double from = sign > 0 ? 250e3 : 450e3;
      for (int k = 0; k < 5000; ++k) cylinder.step(from, cylinder.pilot_pa() + kTransducerNoisePa * noise(), false);
      const auto settled = cylinder.valve_actions();
      double sent = from;
      for (int k = 0; k < 15000; ++k) {
        const double target = from + sign * 12.0 * k;
        if (k % 10 == 0 && std::abs(target - sent) >= step_pa / 2) {  // a control period
          sent = target + sign * step_pa / 2;
          cost.steps += step_pa > 0;
        }
        cylinder.step(sent, cylinder.pilot_pa() + kTransducerNoisePa * noise(), false);
      }
      cost.actions += cylinder.valve_actions() - settled;
    }
    return cost;
  };
  const Cost ramp = follow(0), steps = follow(20e3);
  std::printf("per 100 kPa: ramp %.1f, steps of 20 kPa %.1f (%u actions in %u steps)\n",
              ramp.actions / kTravelHundredsOfKpa, steps.actions / kTravelHundredsOfKpa, steps.actions, steps.steps);
  EXPECT_GE(ramp.actions / kTravelHundredsOfKpa, 18.0);
  EXPECT_GT(steps.actions, 2 * steps.steps);
}

TEST(BrakeCylinder, LocalLoopTracksItsOwnErringSensor) {
  bpl::BrakeCylinder cylinder;
  for (int k = 0; k < 5000; ++k) cylinder.step(400e3, cylinder.pilot_pa() + 50e3, false);  // reads 50 kPa high
  EXPECT_NEAR(cylinder.pressure_pa(), 350e3, 10e3);
}

TEST(BrakeCylinder, WheelSlideProtectionDumps) {
  bpl::BrakeCylinder cylinder;
  for (int k = 0; k < 4000; ++k) cylinder.step(400e3, cylinder.pilot_pa(), false);
  for (int k = 0; k < 1000; ++k) cylinder.step(400e3, cylinder.pilot_pa(), true);
  EXPECT_LT(cylinder.pressure_pa(), 10e3);
}

// Every bogie braked alike on rail that cannot carry it: every axle slides
// at once. The WSP's reference is the fastest axle but falls no faster than
// a train brakes, so it sees that slide too, dumps every bogie, and no wheel
// locks (judged against the fastest axle, which slid with the rest, an axle
// fell to 0.31 of the train's speed).
TEST(TrainModel, WheelSlideProtectionSeesEveryAxleSlidingAtOnce) {
  const auto config = bc::paper_test_train();
  bpl::TrainModel train(config.train,
                        bpl::parse_scenario("name = \"t\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 80\n"
                                            "[adhesion]\nmu = 0.04\n[command]\nmode = \"service\"\nlevel = 100\n",
                                            "test.toml"));
  bpl::Targets targets;
  targets.fresh = true;
  targets.pressure_pa.fill(400e3);
  std::array<bool, bpl::kMaxBogies> dumped{};
  double slowest_over_train = 1;
  for (int k = 0; k < 6000; ++k) {
    train.step(targets);
    for (std::size_t b = 0; b < config.train.bogie_count(); ++b)
      for (std::size_t a = 0; a < bpl::kAxlesPerBogie; ++a) {
        const auto& bogie = train.bogie_readings()[b];
        dumped[b] = dumped[b] || bogie.sliding[a];
        if (k > 2000) slowest_over_train = std::min(slowest_over_train, bogie.axle_speed_mps[a] / train.speed_mps());
      }
  }
  for (std::size_t b = 0; b < config.train.bogie_count(); ++b) EXPECT_TRUE(dumped[b]) << b;
  EXPECT_GT(train.wsp_dumps(), 2 * config.train.bogie_count());
  EXPECT_GT(slowest_over_train, 0.5);
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  auto error_of = [](const std::string& text) {
    try {
      bpl::parse_scenario(text, "bad.toml");
    } catch (const bpl::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("name = \"x\"\n[train]\ninitial_speed_kmh = 400\n"),
            "bad.toml:3: train.initial_speed_kmh: must be between 1 and 160");
  EXPECT_EQ(error_of("name = \"x\"\n\n[friction]\nconstant = \"high\"\n"),
            "bad.toml:4: friction.constant: expected a number");
  EXPECT_EQ(error_of("name = \"x\"\n[train]\nlod = \"AW3\"\n"), "bad.toml:3: train.lod: unknown key");
  EXPECT_EQ(error_of("name = \"x\"\n[command]\nmode = \"brake\"\n"),
            "bad.toml:3: command.mode: expected service, fast, emergency or ato");
  EXPECT_EQ(error_of("name = \"x\"\n[track]\ngradient_per_mille = [[0, 0], [0, 5]]\n"),
            "bad.toml:3: track.gradient_per_mille: x values must increase");
  EXPECT_NE(error_of("name = \"x\"\n[train\n").find("bad.toml:2: "), std::string::npos);
}

// A wet patch: the rail's adhesion along the line, as the gradient is; one number for the whole line.
TEST(Scenario, AdhesionIsANumberOrAProfileAlongTheLine) {
  const auto patch = bpl::parse_scenario(
      "name = \"x\"\n[adhesion]\nmu = [[100, 0.25], [101, 0.06], [160, 0.06], [161, 0.25]]\n", "x.toml");
  EXPECT_EQ(patch.adhesion_mu(0), 0.25);
  EXPECT_EQ(patch.adhesion_mu(130), 0.06);
  EXPECT_EQ(patch.adhesion_mu(500), 0.25);
  EXPECT_EQ(bpl::parse_scenario("name = \"x\"\n[adhesion]\nmu = 0.1\n", "x.toml").adhesion_mu(1e4), 0.1);
  EXPECT_EQ(bpl::parse_scenario("name = \"x\"\n", "x.toml").adhesion_mu(0), 0.25);
  try {
    bpl::parse_scenario("name = \"x\"\n[adhesion]\nmu = [[0, 0.25], [50, 0.9]]\n", "bad.toml");
    ADD_FAILURE() << "no error";
  } catch (const bpl::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:3: adhesion.mu"), std::string::npos) << e.what();
  }
}

TEST(Scenario, LoadNamesAndFrictionLaw) {
  const auto s = bpl::parse_scenario(
      "name = \"x\"\n[train]\nload = \"AW0\"\nreported_load = \"AW3\"\n[friction]\nat_zero = 0.43\nper_kmh = -0.0003\n",
      "x.toml");
  EXPECT_EQ(s.load_fraction, 0.0);
  EXPECT_EQ(s.reported_load_fraction, 1.0);  // given: every air spring reads AW3
  EXPECT_FALSE(s.friction_preset);
  const auto config = bc::paper_test_train();
  bpl::TrainModel train(config.train, s);
  EXPECT_NEAR(train.friction(0), 0.43 - 0.0003 * 140, 1e-9);
}
