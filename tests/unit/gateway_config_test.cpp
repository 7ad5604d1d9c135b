// brake-gatewayd's configuration: the shipped default is valid and equals the
// built-in paper train; every error names the file, line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "brake/config/gateway_config.hpp"

namespace bcf = brake::config;

namespace {

std::string error_of(const std::string& text) {
  try {
    bcf::parse_gateway_config(text, "gw.toml");
  } catch (const bcf::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GatewayConfig, ShippedDefaultIsValidAndIsThePaperTrain) {
  const auto g = bcf::load_gateway_config(BRAKE_SOURCE_DIR "/systemd/brake-gateway.toml");
  const auto paper = brake::control::paper_test_train();
  EXPECT_EQ(g.interface, "can0");
  EXPECT_EQ(g.realtime.priority, 80);
  ASSERT_EQ(g.control.train.car_count, 2u);
  EXPECT_TRUE(g.control.train.cars[0].motor);
  EXPECT_FALSE(g.control.train.cars[1].motor);
  EXPECT_DOUBLE_EQ(g.control.train.cars[1].tare_mass_kg, paper.train.cars[1].tare_mass_kg);
  EXPECT_DOUBLE_EQ(g.control.control.period_s, 0.010);
  EXPECT_DOUBLE_EQ(g.timeouts.feedback_s, 0.025);
  EXPECT_DOUBLE_EQ(g.control.train.max_cylinder_pressure_pa, 600e3);
  for (double kmh : {0.0, 3.0, 12.0, 50.0, 100.0, 140.0}) {
    EXPECT_NEAR(g.control.train.full_service_decel(kmh / 3.6), paper.train.full_service_decel(kmh / 3.6), 1e-5) << kmh;
    EXPECT_NEAR(g.control.train.ed_capability_per_motor_car(kmh / 3.6),
                paper.train.ed_capability_per_motor_car(kmh / 3.6), 1e-6) << kmh;
  }
}

// Each number lands in its own member: every key set to a value of its own,
// none equal to the default it replaces.
TEST(GatewayConfig, EveryNumberIsReadIntoItsOwnMember) {
  const auto g = bcf::parse_gateway_config(R"([control]
lambda_per_s = 1.1
delay_s = 4.2
dead_zone_mps2 = 0.06
beta_limit_mps2 = 0.9
beta_rate_mps3 = 0.3
slide_hold_s = 1.2
slide_confirm_s = 1.3
slide_slip_mps = 0.35
slide_slip_ratio = 0.03
ride_through_s = 0.4
pi_kp = 0.55
pi_ki = 0.45
pi_limit_mps2 = 0.8
measured_decel_tau_s = 0.25
reference_decel_limit_mps2 = 2.1
reference_accel_limit_mps2 = 1.6
[brake]
cylinder_area_m2 = 0.026
spring_force_n = 1600
brake_ratio = 2.6
efficiency = 0.88
preset_friction_motor = 0.33
preset_friction_trailer = 0.37
[curves]
fast_decel_mps2 = 1.25
emergency_decel_mps2 = 1.3
[limits]
jerk_limit_mps3 = 1.1
design_adhesion = 0.17
[supervision]
decel_margin_ratio = 0.25
decel_margin_min_mps2 = 0.06
decel_margin_mps2 = 0.16
decel_time_s = 2.1
decel_from_s = 6.1
min_speed_kmh = 5.4
bogie_band_kpa = 51
bogie_time_s = 1.6
cylinder_dead_time_s = 0.31
cylinder_tau_s = 0.51
load_margin = 0.26
load_time_s = 3.1
load_limit_margin = 0.11
[holding]
speed_kmh = 0.6
pressure_fraction = 0.65
release_time_s = 3.5
rollback_kmh = 0.2
)", "gw.toml");
  const auto& k = g.control.control;
  const std::pair<double, double> control[] = {
      {k.lambda_per_s, 1.1}, {k.delay_s, 4.2}, {k.dead_zone_mps2, 0.06}, {k.beta_limit_mps2, 0.9},
      {k.beta_rate_mps3, 0.3}, {k.slide_hold_s, 1.2}, {k.slide_confirm_s, 1.3}, {k.slide_slip_mps, 0.35}, {k.slide_slip_ratio, 0.03},
      {k.ride_through_s, 0.4}, {k.pi_kp, 0.55}, {k.pi_ki, 0.45}, {k.pi_limit_mps2, 0.8},
      {k.measured_decel_tau_s, 0.25}, {k.reference_decel_limit_mps2, 2.1}, {k.reference_accel_limit_mps2, 1.6}};
  for (std::size_t i = 0; i < std::size(control); ++i)
    EXPECT_DOUBLE_EQ(control[i].first, control[i].second) << "[control] key #" << i + 1;
  const auto& t = g.control.train;
  const std::pair<double, double> train[] = {
      {t.brake.cylinder_area_m2, 0.026}, {t.brake.spring_force_n, 1600}, {t.brake.brake_ratio, 2.6},
      {t.brake.efficiency, 0.88}, {t.brake.preset_friction_motor, 0.33}, {t.brake.preset_friction_trailer, 0.37},
      {t.fast_decel_mps2, 1.25}, {t.emergency_decel_mps2, 1.3}, {t.jerk_limit_mps3, 1.1}, {t.design_adhesion, 0.17}};
  for (std::size_t i = 0; i < std::size(train); ++i)
    EXPECT_DOUBLE_EQ(train[i].first, train[i].second) << "key #" << i + 1 << " of [brake], [curves], [limits]";
  const auto& v = g.control.supervision;
  const std::pair<double, double> supervision[] = {
      {v.decel_margin_ratio, 0.25}, {v.decel_margin_min_mps2, 0.06}, {v.decel_margin_mps2, 0.16},
      {v.decel_time_s, 2.1},       {v.decel_from_s, 6.1},
      {v.min_speed_mps, 1.5},      {v.bogie_band_pa, 51e3},      {v.bogie_time_s, 1.6},
      {v.cylinder_dead_time_s, 0.31}, {v.cylinder_tau_s, 0.51},  {v.load_margin, 0.26},
      {v.load_time_s, 3.1},        {v.load_limit_margin, 0.11}};
  for (std::size_t i = 0; i < std::size(supervision); ++i)
    EXPECT_NEAR(supervision[i].first, supervision[i].second, 1e-9) << "[supervision] key #" << i + 1;
  const auto& h = g.control.holding;
  EXPECT_NEAR(h.speed_mps, 0.6 / 3.6, 1e-12);
  EXPECT_EQ(h.pressure_fraction, 0.65);
  EXPECT_EQ(h.release_time_s, 3.5);
  EXPECT_NEAR(h.rollback_mps, 0.2 / 3.6, 1e-12);
}

TEST(GatewayConfig, AnEmptyFileIsThePaperTrain) {
  const auto g = bcf::parse_gateway_config("", "gw.toml");
  EXPECT_EQ(g.control.train.car_count, 2u);
  EXPECT_EQ(g.control.control.mode, brake::control::Mode::decel);
}

TEST(GatewayConfig, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("[can]\ninterface = 5\n"), "gw.toml:2: can.interface: expected a string");
  EXPECT_EQ(error_of("[control]\n\nmode = \"fast\"\n"), "gw.toml:3: control.mode: expected nominal, decel, pi or adaptive");
  EXPECT_EQ(error_of("[brake]\nefficency = 0.9\n"), "gw.toml:2: brake.efficency: unknown key");
  EXPECT_EQ(error_of("[realtime]\npriority = 120\n"), "gw.toml:2: realtime.priority: must be between 0 and 99");
  EXPECT_EQ(error_of("[recorder]\nafter_s = 0\n"), "gw.toml:2: recorder.after_s: must be between 1 and 120");
  EXPECT_EQ(error_of("[timeouts]\nfeedback_ms = 5\n"), "gw.toml:2: timeouts.feedback_ms: shorter than one control period");
  // validate()'s engineering limits point at the key's line too, per car.
  EXPECT_EQ(error_of("[[train.cars]]\nmotor = true\n[[train.cars]]\nmotor = false\ntare_mass_kg = 500\n"),
            "gw.toml:5: train.cars[1].tare_mass_kg: between 1 t and 200 t");
  EXPECT_EQ(error_of("[control]\nadaptive_slide_recovery_mps3 = -0.1\n"),
            "gw.toml:2: control.adaptive_slide_recovery_mps3: 0 to 10 m/s^3");
  EXPECT_EQ(error_of("[control]\nslide_hold_s = 1.0\nadaptive_creep_release_s = 0.5\n"),
            "gw.toml:3: control.adaptive_creep_release_s: control.slide_hold_s to 60 s");
  EXPECT_EQ(error_of("[supervision]\ndecel_margin_min_mps2 = 0.2\n"),
            "gw.toml:2: supervision.decel_margin_min_mps2: positive, at most supervision.decel_margin_mps2");
  EXPECT_EQ(error_of("[[train.cars]]\ntare_mass_kg = 30000\n"), "gw.toml:1: train.cars: car 1 needs motor = true|false");
  EXPECT_EQ(error_of("[[train.cars]]\nmotor = true\nwheels = 4\n"), "gw.toml:3: train.cars[0].wheels: unknown key");
  EXPECT_EQ(error_of("[load]\nair_spring_aw0_kpa = 600\n"),
            "gw.toml: load.air_spring_aw3_kpa: above air_spring_aw0_kpa, both positive");
  EXPECT_EQ(error_of("[curves]\nfull_service = [[0, 1.0], [0, 1.1]]\n"),
            "gw.toml:2: curves.full_service: x values must increase");
  EXPECT_EQ(error_of("[control\n"), error_of("[control\n"));
  EXPECT_EQ(error_of("[control\n").rfind("gw.toml:1: ", 0), 0u);
}

TEST(GatewayConfig, ACarWithoutMassesGetsTheDefaultsOfItsKind) {
  const auto g = bcf::parse_gateway_config("[[train.cars]]\nmotor = true\n[[train.cars]]\nmotor = false\n", "gw.toml");
  EXPECT_DOUBLE_EQ(g.control.train.cars[0].rotating_mass_factor, 0.10);
  EXPECT_DOUBLE_EQ(g.control.train.cars[1].rotating_mass_factor, 0.06);
}

TEST(GatewayConfig, MissingFileIsAnError) {
  EXPECT_THROW(bcf::load_gateway_config("/nonexistent/brake-gateway.toml"), bcf::ConfigError);
}

TEST(GatewayConfig, UdsIdsAreElevenBitDistinctAndNotTheBrakeProtocols) {
  const auto g = bcf::parse_gateway_config("[uds]\nrequest_id = 0x6F1\nresponse_id = 0x6F9\nsession_timeout_s = 10\n",
                                           "gw.toml");
  EXPECT_EQ(g.uds.request_id, 0x6F1u);
  EXPECT_EQ(g.uds.response_id, 0x6F9u);
  EXPECT_DOUBLE_EQ(g.uds.session_timeout_s, 10);
  EXPECT_EQ(g.uds.padding, 0xCC) << "ISO 15765-2's padding byte by default";
  EXPECT_EQ(bcf::parse_gateway_config("[uds]\npadding = -1\n", "gw.toml").uds.padding, -1);
  EXPECT_EQ(error_of("[uds]\npadding = 256\n"), "gw.toml:2: uds.padding: must be between -1 and 255");
  EXPECT_EQ(error_of("[uds]\nrequest_id = 0x800\n"), "gw.toml:2: uds.request_id: must be between 0 and 2047");
  EXPECT_EQ(error_of("[uds]\nrequest_id = 0x401\n"), "gw.toml:2: uds.request_id: an ID the brake protocol uses (CarTarget)");
  EXPECT_EQ(error_of("[uds]\nrequest_id = 0x7E8\n"), "gw.toml:2: uds.request_id: the same ID as uds.response_id")
      << "the default response ID";
  EXPECT_NE(error_of("[uds]\nsession_timeout_s = 0.5\n").find("uds.session_timeout_s"), std::string::npos);
}

TEST(GatewayConfig, RedundancyIsOffByDefaultAndRangeChecked) {
  const auto off = bcf::parse_gateway_config("", "gw.toml").redundancy;
  EXPECT_FALSE(off.enabled) << "a single gateway, as before";
  EXPECT_EQ(off.takeover_periods, 2u);
  const auto g = bcf::parse_gateway_config(
      "[redundancy]\nenabled = true\nnode = 1\npriority = 7\ntakeover_periods = 3\nlisten_ms = 250\n", "gw.toml");
  EXPECT_TRUE(g.redundancy.enabled);
  EXPECT_EQ(g.redundancy.node, 1);
  EXPECT_EQ(g.redundancy.priority, 7);
  EXPECT_EQ(g.redundancy.takeover_periods, 3u);
  EXPECT_DOUBLE_EQ(g.redundancy.listen_s, 0.25);
  EXPECT_EQ(error_of("[redundancy]\nnode = 2\n"), "gw.toml:2: redundancy.node: must be between 0 and 1");
  EXPECT_EQ(error_of("[redundancy]\npriority = 0\n"), "gw.toml:2: redundancy.priority: must be between 1 and 15");
  EXPECT_EQ(error_of("[redundancy]\ntakeover_periods = 1\n"),
            "gw.toml:2: redundancy.takeover_periods: must be between 2 and 50");
  EXPECT_EQ(error_of("[redundancy]\nenabled = true\ntakeover_periods = 10\nlisten_ms = 150\n"),
            "gw.toml:4: redundancy.listen_ms: shorter than two takeover times");
}

TEST(GatewayConfig, TheFileCrcIsZlibsCrc32OfItsBytes) {
  const auto file = std::filesystem::temp_directory_path() / "brake-crc-test.toml";
  std::ofstream(file) << "hello";  // not a valid configuration: parsed as TOML, "hello" is a key without value
  EXPECT_THROW(bcf::load_gateway_config(file), bcf::ConfigError);
  std::ofstream(file) << "[can]\ninterface = \"vcan0\"\n";
  // python3 -c 'import zlib; print(hex(zlib.crc32(b"[can]\ninterface = \"vcan0\"\n")))'
  EXPECT_EQ(bcf::load_gateway_config(file).file_crc32, 0xc3541468u);
  std::filesystem::remove(file);
}

TEST(GatewayConfig, TheSecretFileMustBeOwnersOnlyAndLongEnough) {
  const auto file = std::filesystem::temp_directory_path() / "brake-secret-test";
  std::ofstream(file) << "0123456789abcdef0123\n";
  std::filesystem::permissions(file, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const auto ok = bcf::read_secret_file(file);
  EXPECT_EQ(ok.problem, "");
  EXPECT_EQ(std::string(ok.bytes.begin(), ok.bytes.end()), "0123456789abcdef0123") << "trailing white space dropped";
  std::filesystem::permissions(file, std::filesystem::perms::group_read, std::filesystem::perm_options::add);
  const auto shared = bcf::read_secret_file(file);
  EXPECT_EQ(shared.problem, file.string() + ": mode 0640, others may read it (chmod 600)");
  EXPECT_TRUE(shared.bytes.empty());
  std::filesystem::permissions(file, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::ofstream(file) << "short\n";
  EXPECT_EQ(bcf::read_secret_file(file).problem, file.string() + ": shorter than 16 bytes");
  std::filesystem::remove(file);
  EXPECT_EQ(bcf::read_secret_file(file).problem, file.string() + ": No such file or directory");
}
