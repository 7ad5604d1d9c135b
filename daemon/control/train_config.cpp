#include "brake/control/train_config.hpp"

#include <cmath>

namespace brake::control {
namespace {
constexpr double kmh(double v) { return v / 3.6; }
}  // namespace

std::string mode_list() {
  std::string list;
  for (std::size_t i = 0; i < kModeNames.size(); ++i)
    list += (i == 0 ? "" : i + 1 == kModeNames.size() ? " or " : ", ") + std::string(kModeNames[i]);
  return list;
}

std::size_t TrainConfig::motor_count() const {
  std::size_t n = 0;
  for (std::size_t c = 0; c < car_count; ++c) n += cars[c].motor ? 1 : 0;
  return n;
}

Curve table1_full_service() {
  // 0-5 km/h: 0.9391; 5-20: 0.015727 v + 0.8605; 20-80: 1.175; 80-140: 1.5217 - 0.004333 v.
  return Curve{{kmh(0), 0.9391},
               {kmh(5), 0.015727 * 5 + 0.8605},
               {kmh(20), 0.015727 * 20 + 0.8605},
               {kmh(80), 1.5217 - 0.004333 * 80},
               {kmh(140), 1.5217 - 0.004333 * 140}};
}

Config paper_test_train() {
  Config c;
  auto& t = c.train;
  t.car_count = 2;
  t.cars[0] = {.motor = true, .tare_mass_kg = 38000, .aw3_payload_kg = 10000, .rotating_mass_factor = 0.10};
  t.cars[1] = {.motor = false, .tare_mass_kg = 34000, .aw3_payload_kg = 10000, .rotating_mass_factor = 0.06};
  t.full_service_decel = table1_full_service();
  // 70 kN per motor car up to 70 km/h, constant power above. ED fades out
  // below 8 km/h; blending hands over to EP from 18 km/h down to 5 km/h, slowly
  // enough for the cylinders' fill time (about 1.6 s) to follow.
  t.ed_capability_per_motor_car = Curve{{kmh(5), 0},      {kmh(18), 70e3},     {kmh(70), 70e3},
                                        {kmh(90), 54.4e3}, {kmh(110), 44.5e3}, {kmh(140), 35e3}};
  return c;
}

std::vector<std::string> validate(const Config& config) {
  std::vector<std::string> errors;
  auto require = [&](bool ok, const std::string& key, const char* what) {
    if (!ok) errors.push_back(key + ": " + what);
  };
  const auto& t = config.train;
  const auto& k = config.control;
  require(t.car_count >= 1 && t.car_count <= kMaxCars, "train.cars", "1 to 8 cars");
  for (std::size_t i = 0; i < t.car_count && i < kMaxCars; ++i) {
    const std::string car = "train.cars[" + std::to_string(i) + "].";
    require(t.cars[i].tare_mass_kg > 1000 && t.cars[i].tare_mass_kg < 200e3, car + "tare_mass_kg",
            "between 1 t and 200 t");
    require(t.cars[i].aw3_payload_kg >= 0 && t.cars[i].aw3_payload_kg < 100e3, car + "aw3_payload_kg",
            "between 0 and 100 t");
    require(t.cars[i].rotating_mass_factor >= 0 && t.cars[i].rotating_mass_factor < 0.5,
            car + "rotating_mass_factor", "between 0 and 0.5");
  }
  const auto& b = t.brake;
  require(b.cylinders_per_bogie >= 1 && b.cylinders_per_bogie <= 8, "brake.cylinders_per_bogie", "1 to 8");
  require(b.cylinder_area_m2 > 0 && b.cylinder_area_m2 < 0.2, "brake.cylinder_area_m2", "between 0 and 0.2 m^2");
  require(b.spring_force_n >= 0 && b.spring_force_n < b.cylinder_area_m2 * t.max_cylinder_pressure_pa,
          "brake.spring_force_n", "non-negative and below the force of the maximum pressure");
  require(b.brake_ratio > 0 && b.brake_ratio < 20, "brake.brake_ratio", "between 0 and 20");
  require(b.efficiency > 0 && b.efficiency <= 1, "brake.efficiency", "in (0, 1]");
  require(b.preset_friction_motor > 0.05 && b.preset_friction_motor < 1, "brake.preset_friction_motor",
          "between 0.05 and 1");
  require(b.preset_friction_trailer > 0.05 && b.preset_friction_trailer < 1, "brake.preset_friction_trailer",
          "between 0.05 and 1");
  require(t.load.air_spring_aw3_pa > t.load.air_spring_aw0_pa && t.load.air_spring_aw0_pa > 0,
          "load.air_spring_aw3_kpa", "above air_spring_aw0_kpa, both positive");
  require(!t.full_service_decel.empty(), "curves.full_service", "at least one point");
  for (const auto& p : t.full_service_decel.points())
    require(p.y > 0 && p.y <= 2.0, "curves.full_service", "decelerations in (0, 2] m/s^2");
  require(t.fast_decel_mps2 > 0 && t.fast_decel_mps2 <= 2.0, "curves.fast_decel_mps2", "in (0, 2]");
  require(t.emergency_decel_mps2 > 0 && t.emergency_decel_mps2 <= 2.0, "curves.emergency_decel_mps2", "in (0, 2]");
  for (const auto& p : t.ed_capability_per_motor_car.points())
    require(p.y >= 0 && p.y <= 400e3, "curves.ed_capability", "forces in [0, 400] kN");
  require(t.max_cylinder_pressure_pa > 0 && t.max_cylinder_pressure_pa <= 1000e3, "limits.max_cylinder_pressure_kpa",
          "in (0, 1000] kPa");
  require(t.jerk_limit_mps3 > 0, "limits.jerk_limit_mps3", "positive");
  require(t.pressure_rate_limit_pa_per_s > 0, "limits.pressure_rate_limit_kpa_per_s", "positive");
  require(t.design_adhesion > 0 && t.design_adhesion < 0.5, "limits.design_adhesion", "in (0, 0.5)");
  require(k.period_s >= 0.001 && k.period_s <= 0.1, "control.period_ms", "1 to 100 ms");
  require(k.lambda_per_s > 0 && k.lambda_per_s < 0.5 / k.period_s, "control.lambda_per_s",
          "positive and well below the sampling rate");
  require(k.delay_s >= 0 && k.delay_s < 60, "control.delay_s", "0 to 60 s");
  require(k.dead_zone_mps2 >= 0 && k.dead_zone_mps2 < 0.5, "control.dead_zone_mps2", "0 to 0.5 m/s^2");
  require(k.beta_limit_mps2 > 0 && k.beta_limit_mps2 <= 2, "control.beta_limit_mps2", "in (0, 2] m/s^2");
  require(k.beta_rate_mps3 >= 0 && k.beta_rate_mps3 <= 10, "control.beta_rate_mps3", "0 to 10 m/s^3 (0: steps)");
  require(k.pi_kp >= 0 && k.pi_ki >= 0, "control.pi_kp", "PI gains non-negative");
  require(k.pi_limit_mps2 > 0 && k.pi_limit_mps2 <= 2, "control.pi_limit_mps2", "in (0, 2] m/s^2");
  require(k.slide_hold_s >= 0 && k.slide_hold_s < 10, "control.slide_hold_s", "0 to 10 s");
  require(k.slide_confirm_s > 0 && k.slide_confirm_s <= 10, "control.slide_confirm_s", "in (0, 10] s");
  require(k.slide_slip_mps > 0 && k.slide_slip_mps < 5, "control.slide_slip_mps", "in (0, 5) m/s");
  require(k.slide_slip_ratio >= 0 && k.slide_slip_ratio < 0.5, "control.slide_slip_ratio", "0 to 0.5");
  require(k.ride_through_s >= 0 && k.ride_through_s <= 5, "control.ride_through_s", "0 to 5 s");
  require(k.adaptive_lambda_per_s > 0 && k.adaptive_lambda_per_s < 0.5 / k.period_s, "control.adaptive_lambda_per_s",
          "positive and well below the sampling rate");
  require(k.adaptive_min_delay_s >= 0 && k.adaptive_min_delay_s <= 10, "control.adaptive_min_delay_s", "0 to 10 s");
  require(k.adaptive_settled_sd_mps2 > 0 && k.adaptive_settled_sd_mps2 <= 0.5, "control.adaptive_settled_sd_mps2",
          "in (0, 0.5] m/s^2");
  require(k.adaptive_dead_zone_mps2 >= 0 && k.adaptive_dead_zone_mps2 < 0.5, "control.adaptive_dead_zone_mps2",
          "0 to 0.5 m/s^2");
  require(k.adaptive_inner_dead_zone_mps2 >= 0 && k.adaptive_inner_dead_zone_mps2 <= k.adaptive_dead_zone_mps2,
          "control.adaptive_inner_dead_zone_mps2", "0 to control.adaptive_dead_zone_mps2");
  require(k.adaptive_inner_time_s > 0 && k.adaptive_inner_time_s <= 30, "control.adaptive_inner_time_s",
          "in (0, 30] s");
  require(k.adaptive_rate_mps3 > 0 && k.adaptive_rate_mps3 <= 10, "control.adaptive_rate_mps3", "in (0, 10] m/s^3");
  require(k.adaptive_slide_recovery_mps3 >= 0 && k.adaptive_slide_recovery_mps3 <= 10,
          "control.adaptive_slide_recovery_mps3", "0 to 10 m/s^3");
  require(k.adaptive_creep_lookback_s > 0 && k.adaptive_creep_lookback_s <= 5, "control.adaptive_creep_lookback_s",
          "in (0, 5] s");
  require(k.adaptive_creep_release_s >= k.slide_hold_s && k.adaptive_creep_release_s <= 60,
          "control.adaptive_creep_release_s", "control.slide_hold_s to 60 s");
  require(k.adaptive_trim_limit_mps2 >= 0 && k.adaptive_trim_limit_mps2 <= 0.2, "control.adaptive_trim_limit_mps2",
          "0 to 0.2 m/s^2");
  require(k.adaptive_trim_time_s > 0 && k.adaptive_trim_time_s <= 60, "control.adaptive_trim_time_s", "in (0, 60] s");
  require(k.adaptive_ed_lag_s > 0 && k.adaptive_ed_lag_s <= 2, "control.adaptive_ed_lag_s", "in (0, 2] s");
  require(k.adaptive_ep_lead_s >= 0 && k.adaptive_ep_lead_s <= 1, "control.adaptive_ep_lead_s", "in [0, 1] s");
  require(k.measured_decel_tau_s > 0, "control.measured_decel_tau_s", "positive");
  require(k.reference_decel_limit_mps2 > t.emergency_decel_mps2, "control.reference_decel_limit_mps2",
          "above the emergency deceleration");
  require(k.reference_accel_limit_mps2 > 0, "control.reference_accel_limit_mps2", "positive");
  const auto& v = config.supervision;
  require(v.decel_margin_ratio > 0 && v.decel_margin_ratio <= 1, "supervision.decel_margin_ratio", "in (0, 1]");
  require(v.decel_margin_min_mps2 > 0 && v.decel_margin_min_mps2 <= v.decel_margin_mps2,
          "supervision.decel_margin_min_mps2", "positive, at most supervision.decel_margin_mps2");
  require(v.decel_margin_mps2 > 0 && v.decel_margin_mps2 <= 1, "supervision.decel_margin_mps2", "in (0, 1] m/s^2");
  require(v.decel_time_s > 0 && v.decel_time_s <= 30, "supervision.decel_time_s", "in (0, 30] s");
  require(v.decel_from_s >= 0 && v.decel_from_s <= 60, "supervision.decel_from_s", "0 to 60 s");
  require(v.min_speed_mps >= 0 && v.min_speed_mps <= 30, "supervision.min_speed_kmh", "0 to 108 km/h");
  require(v.bogie_band_pa > 0 && v.bogie_band_pa <= t.max_cylinder_pressure_pa, "supervision.bogie_band_kpa",
          "positive, at most the maximum pressure");
  require(v.bogie_time_s > 0 && v.bogie_time_s <= 30, "supervision.bogie_time_s", "in (0, 30] s");
  require(v.cylinder_dead_time_s >= 0 && v.cylinder_dead_time_s <= 1.2, "supervision.cylinder_dead_time_s",
          "0 to 1.2 s");
  require(v.cylinder_tau_s > 0 && v.cylinder_tau_s <= 5, "supervision.cylinder_tau_s", "in (0, 5] s");
  require(v.load_margin > 0 && v.load_margin <= 2, "supervision.load_margin", "in (0, 2]");
  require(v.load_time_s > 0 && v.load_time_s <= 60, "supervision.load_time_s", "in (0, 60] s");
  require(v.load_limit_margin >= 0 && v.load_limit_margin <= 1, "supervision.load_limit_margin", "0 to 1");
  const auto& h = config.holding;
  require(h.speed_mps > 0 && h.speed_mps <= 5 / 3.6, "holding.speed_kmh", "in (0, 5] km/h");
  require(h.pressure_fraction > 0 && h.pressure_fraction <= 1.5, "holding.pressure_fraction", "in (0, 1.5]");
  require(h.release_time_s >= 0 && h.release_time_s <= 60, "holding.release_time_s", "0 to 60 s");
  require(h.rollback_mps > 0 && h.rollback_mps < h.speed_mps, "holding.rollback_kmh",
          "positive and below holding.speed_kmh");
  return errors;
}

}  // namespace brake::control
