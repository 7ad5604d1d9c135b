#pragma once
// Everything the braking-force management knows about the train and its own
// tuning. SI units throughout; the paper's test train is the default.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "brake/control/curve.hpp"

namespace brake::control {

inline constexpr std::size_t kMaxCars = 8;
inline constexpr std::size_t kBogiesPerCar = 2;
inline constexpr std::size_t kAxlesPerBogie = 2;
inline constexpr std::size_t kMaxBogies = kMaxCars * kBogiesPerCar;
inline constexpr double kGravity = 9.80665;

enum class Mode : unsigned char { nominal, decel, pi, adaptive };
// The modes as the configuration and the command lines spell them, in enum order.
inline constexpr std::array<std::string_view, 4> kModeNames = {"nominal", "decel", "pi", "adaptive"};
// All of them as a list, for messages: "nominal, decel, pi or adaptive".
std::string mode_list();
constexpr std::string_view mode_name(Mode mode) noexcept { return kModeNames[static_cast<std::size_t>(mode)]; }
constexpr std::optional<Mode> mode_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kModeNames.size(); ++i)
    if (kModeNames[i] == name) return static_cast<Mode>(i);
  return std::nullopt;
}
// What beta_hat_final may do while an axle slides: hold (default), or rise
// and hold as the paper words it (section 4.2).
enum class SlideRule : unsigned char { hold, rise_or_hold };

struct CarConfig {
  bool motor = false;
  double tare_mass_kg = 0;
  double aw3_payload_kg = 0;  // passenger mass at AW3 (crush load)
  double rotating_mass_factor = 0;
};

// Eq. (3): F = sum_j (p_j*A - F_s) * delta * eta * f_j
struct BrakeEquipment {
  int cylinders_per_bogie = 4;
  double cylinder_area_m2 = 0.025;
  double spring_force_n = 1500;
  double brake_ratio = 2.5;  // delta
  double efficiency = 0.9;   // eta
  double preset_friction_motor = 0.34;
  double preset_friction_trailer = 0.36;
};

// Air-spring pressure of one bogie at AW0 and at AW3; linear in between.
struct LoadSensing {
  double air_spring_aw0_pa = 300e3;
  double air_spring_aw3_pa = 500e3;
};

struct TrainConfig {
  std::array<CarConfig, kMaxCars> cars{};
  std::size_t car_count = 0;
  BrakeEquipment brake;
  LoadSensing load;
  Curve full_service_decel;             // x: speed m/s, y: deceleration m/s^2 (Table 1)
  double fast_decel_mps2 = 1.2;
  double emergency_decel_mps2 = 1.2;
  Curve ed_capability_per_motor_car;    // x: speed m/s, y: force N; what blending may ask of ED
  double max_cylinder_pressure_pa = 600e3;
  double jerk_limit_mps3 = 1.0;         // on the target deceleration (not in emergency)
  double pressure_rate_limit_pa_per_s = 1.5e6;
  double design_adhesion = 0.16;        // EP+ED per bogie never above this * static load

  std::size_t bogie_count() const { return car_count * kBogiesPerCar; }
  std::size_t motor_count() const;
};

struct ControlConfig {
  Mode mode = Mode::decel;
  double period_s = 0.010;
  // Paper section 3 and 4.
  double lambda_per_s = 1.0;        // estimator cut-off (not given in the paper; see README)
  double delay_s = 4.0;             // beta_hat applied only from 4 s after brake initiation
  double dead_zone_mps2 = 0.05;     // c0
  double beta_rate_mps3 = 0.25;     // the applied beta follows beta_hat_final's steps at most this fast; 0: steps
  double beta_limit_mps2 = 1.0;     // |beta_hat_final| bound: a failed sensor cannot ask for unlimited force
  SlideRule slide_rule = SlideRule::hold;
  double slide_hold_s = 1.0;        // a slide flag counts this long after it clears (anti-skid rule)
  double slide_confirm_s = 1.0;     // an axle below the reference unflagged longer than this is no slide
  double slide_slip_mps = 0.3;      // an axle this much (plus slide_slip_ratio of the speed) below the
  double slide_slip_ratio = 0.02;   //   reference slides, whether or not its WSP unit flags it yet
  double ride_through_s = 0.5;      // unusable feedback shorter than this keeps beta_hat (a late frame is not a new brake)
  // The adaptive mode (gain_disturbance_estimator.hpp): a = k u + d estimated, u = (target - d) / k applied.
  double adaptive_lambda_per_s = 3.5;     // its filter on speed and nominal deceleration
  double adaptive_min_delay_s = 0.5;      // applied no earlier than this after initiation ...
  double adaptive_settled_sd_mps2 = 0.12;  // ... and once the command it gives is this certain
  double adaptive_dead_zone_mps2 = 0.03;  // the estimate applied moves when it is off by this at the target ...
  double adaptive_inner_dead_zone_mps2 = 0.01;  // ... or by this for adaptive_inner_time_s
  double adaptive_inner_time_s = 2.0;  // and, from delay_s on, after a move to less force: the next needs only that band
  double adaptive_rate_mps3 = 2.0;        // and reaches the cylinders at most this fast
  // After a slide the correction may add no force beyond its value then; the
  // bound rises at this rate once the axles hold (poor rail is patchy), at
  // half of it after each further slide.
  double adaptive_slide_recovery_mps3 = 0.4;
  // A slide is flagged once an axle has crept away from the others, and the
  // creep reads as a train braking too hard: at a slide the estimate goes back
  // this far, and the correction from then on takes no force away beyond
  // its value then, until no axle has slid for adaptive_creep_release_s; that
  // bound then falls at the rate the other rises.
  double adaptive_creep_lookback_s = 1.0;
  double adaptive_creep_release_s = 3.0;
  double adaptive_ed_lag_s = 0.15;        // how fast a traction unit follows its request
  double adaptive_ep_lead_s = 0.3;        // EP is sent the target's ramp this far ahead: the cylinders' dead time
  // What the estimate does not explain (the cylinders' delivery, the lags) is
  // integrated over adaptive_trim_time_s, within +-adaptive_trim_limit_mps2.
  double adaptive_trim_limit_mps2 = 0.05;
  double adaptive_trim_time_s = 4.0;
  // The PI deceleration-feedback reference (Nankyo et al., the paper's [6-8]).
  // A small proportional gain: the measured deceleration scatters (phonic wheels), and kp passes it to the valves.
  double pi_kp = 0.1;
  double pi_ki = 0.4;               // 1/s
  double pi_limit_mps2 = 1.0;       // bound of the PI correction (anti-windup clamp)
  // Measured deceleration and reference speed.
  double measured_decel_tau_s = 0.3;
  double reference_decel_limit_mps2 = 2.0;  // the reference may not fall faster: sliding axles read low
  double reference_accel_limit_mps2 = 1.5;
};

// What the gateway watches around the control (supervision.hpp).
struct SupervisionConfig {
  // decel_shortfall / decel_excess: the mean this far from the target's, a
  // fraction of it between the two bounds. A stop's length goes with the
  // deceleration's fraction: 0.15 m/s^2 short of a third of full service is
  // a stop nearly twice as long, of full service a sixth longer.
  double decel_margin_ratio = 0.2;
  double decel_margin_min_mps2 = 0.05;  // the measurement's and an unknown gradient's (5 per mille) share
  double decel_margin_mps2 = 0.15;
  double decel_margin_at(double target_mps2) const noexcept {
    return std::clamp(decel_margin_ratio * std::abs(target_mps2), decel_margin_min_mps2, decel_margin_mps2);
  }
  double decel_time_s = 2.0;         // on average over this long
  double decel_from_s = 2.5;         // after initiation: the build-up is no fault (an excess in decel and pi: after their delay too)
  double min_speed_mps = 5 / 3.6;    // below, the last metres: deceleration is not measured well enough
  double bogie_band_pa = 50e3;       // a bogie this far from what its target should have given ...
  double bogie_time_s = 1.5;         // ... for this long has failed
  double cylinder_dead_time_s = 0.3; // how a working cylinder follows its target
  double cylinder_tau_s = 0.5;
  double load_margin = 0.25;         // the mass the loop implies (1/k: a gradient is no mass) is this much over the reading's ...
  double load_time_s = 3.0;          // ... for this long: the reading is implausible
  double load_limit_margin = 0.1;    // the mass the limits defend: at most AW3 plus this
};

// The holding brake at standstill (holding_brake.hpp).
struct HoldingConfig {
  double speed_mps = 0.5 / 3.6;       // held below this speed with a brake demand
  double pressure_fraction = 0.7;     // of the bogie's full-service pressure at its load reading
  double release_time_s = 3.0;        // after traction is requested, at the latest (no effort reported)
  double rollback_mps = 0.1 / 3.6;    // moving faster than this while held is rolling back
};

struct Config {
  TrainConfig train;
  ControlConfig control;
  SupervisionConfig supervision;
  HoldingConfig holding;
};

// The paper's test train: 1 motor car + 1 trailer, Table 1 curves, preset
// friction 0.34 (motor) / 0.36 (trailer). Masses and brake rigging are not in
// the paper; ours are those of a typical B-type metro car (README).
Config paper_test_train();

// Table 1, full-service braking, as a curve over speed in m/s.
Curve table1_full_service();

// Problems as "key: what is wrong"; empty when the configuration is usable.
std::vector<std::string> validate(const Config& config);

}  // namespace brake::control
