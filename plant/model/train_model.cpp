#include "brake/plant/train_model.hpp"

#include <algorithm>
#include <cmath>

#include "brake/control/brake_force.hpp"

namespace brake::plant {
namespace {

using control::kBogiesPerCar;
using control::kGravity;
constexpr std::size_t kAxlesPerCar = kBogiesPerCar * kAxlesPerBogie;

// Sensor models (sources in README, "Plant"):
constexpr double kSpeedNoiseMps = 0.003;      // pulse-generator jitter at 10 ms
constexpr double kPressureNoisePa = 1.5e3;    // 0.15 % of a 1 MPa transducer
constexpr double kLoadNoisePa = 2e3;
constexpr double kEdNoiseN = 300;
constexpr double kEdTauS = 0.15;              // traction unit's force response
// Wheel-slide protection: dump when an axle is this much slower than the
// reference speed, as a WSP unit does: the fastest axle, but falling no faster
// than a train can brake (emergency on strong pads up a steep gradient stays
// below 2.5 m/s^2; a sliding axle falls faster). With every axle braked alike
// (an all-motor train on poor rail) all slide at once, and the fastest of
// them is no train's speed.
constexpr double kWspReferenceDecelMps2 = 2.5;
constexpr double kWspDumpSlipMps = 0.5;
constexpr double kWspDumpSlipRatio = 0.04;
constexpr double kWspReleaseSlipMps = 0.15;
constexpr double kKineticAdhesionRatio = 0.85;  // sliding adhesion below the peak

// What a motor car's ED brake can physically give: 70 kN to 70 km/h, constant
// power above, fading out between 8 and 3 km/h; or what the configuration
// says blending may ask of it, where that is more (a train with stronger
// motors, or a later fade, has them).
double ed_limit_n(const control::TrainConfig& train, double speed_mps) noexcept {
  static const control::Curve typical{{3 / 3.6, 0},      {8 / 3.6, 70e3},     {70 / 3.6, 70e3},
                                      {90 / 3.6, 54.4e3}, {110 / 3.6, 44.5e3}, {140 / 3.6, 35e3}};
  return std::max(typical(speed_mps), train.ed_capability_per_motor_car(speed_mps));
}

}  // namespace

TrainModel::TrainModel(const control::TrainConfig& train, const Scenario& scenario)
    : train_(train),
      scenario_(scenario),
      true_(make_true_train(train, scenario)),
      noise_(scenario.seed),
      ed_lag_gain_(1 - std::exp(-kStep / kEdTauS)) {
  speed_ = scenario.initial_speed_mps;
  for (std::size_t c = 0; c < train_.car_count; ++c) {
    const auto& car = true_.cars[c];
    mass_static_kg_ += car.mass_kg;
    mass_equivalent_kg_ += car.mass_kg * (1 + car.rotating_mass_factor);
    axle_normal_force_n_[c] = car.mass_kg * kGravity / kAxlesPerCar;
    axle_rotating_mass_kg_[c] = car.mass_kg * car.rotating_mass_factor / kAxlesPerCar;
  }
  decel_per_force_ = 1 / mass_equivalent_kg_;
  motor_cars_ = train_.motor_count();
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) {
    cylinders_[b] = BrakeCylinder(true_.bogies[b].cylinder, kStep);
    preset_friction_[b] = friction(b);
  }
  for (std::size_t a = 0; a < train_.bogie_count() * kAxlesPerBogie; ++a) {
    axles_[a].speed_mps = speed_;
    const auto& axle = true_.axles[a];
    // A worn wheel turns faster than the train, and the bogie unit converts with the nominal diameter.
    reading_per_speed_[a] = 1 / axle.wheel_diameter_factor;
    if (axle.tacho_pulses_per_rev <= 0) continue;
    pulse_sensors_ = true;
    tachos_[a] = PulseSpeedSensor(axle.tacho_pulses_per_rev, kNominalWheelDiameterM,
                                  kNominalWheelDiameterM * axle.wheel_diameter_factor, axle.tacho_timeout_s, speed_,
                                  true_.tacho_seed * 64 + a);
  }
  start_faults();
  target_decel_ = demanded_decel_mps2(scenario_, train_, time_, speed_);
  update_sensors();
}

double TrainModel::friction(std::size_t bogie) const noexcept {
  const std::size_t car = bogie / kBogiesPerCar;
  const double f = scenario_.friction_preset
                       ? (train_.cars[car].motor ? train_.brake.preset_friction_motor
                                                 : train_.brake.preset_friction_trailer)
                       : friction_law();
  return f * true_.bogies[bogie].friction_factor;
}

double TrainModel::friction_law() const noexcept {
  return std::max(0.05, scenario_.friction_at_zero + scenario_.friction_per_kmh * speed_ * 3.6);
}

// Faults whose onset has come: a bogie cut out, a leak, an ED trip. Looked at
// only when the earliest pending one is due, so a train without faults pays nothing.
void TrainModel::start_faults() noexcept {
  next_fault_s_ = kNeverS;
  auto due = [&](double at_s) {
    if (at_s <= time_) return true;
    next_fault_s_ = std::min(next_fault_s_, at_s);
    return false;
  };
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) {
    const auto& bogie = true_.bogies[b];
    if (due(bogie.cut_out_at_s)) cylinders_[b].fail_inflate_valve();
    if (bogie.leak_per_s > 0 && due(bogie.leak_at_s)) cylinders_[b].set_leak(bogie.leak_per_s, kStep);
  }
  for (std::size_t c = 0; c < train_.car_count; ++c)
    if (true_.cars[c].motor && due(true_.cars[c].ed_trip_at_s)) ed_tripped_[c] = true;
}

std::uint16_t TrainModel::faulty_bogies() const noexcept {
  std::uint16_t bits = 0;
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) {
    const auto& bogie = true_.bogies[b];
    if (!std::isnan(bogie.pressure_stuck_pa) || bogie.cut_out_at_s <= time_) bits |= static_cast<std::uint16_t>(1u << b);
  }
  return bits;
}

std::uint16_t TrainModel::tripped_ed_cars() const noexcept {
  std::uint16_t bits = 0;
  for (std::size_t c = 0; c < train_.car_count; ++c)
    if (ed_tripped_[c]) bits |= static_cast<std::uint16_t>(1u << c);
  return bits;
}

// What a bogie's pressure transducer reads, as its bogie unit's loop and its
// BogieFeedback both see it.
double TrainModel::transducer_pa(std::size_t bogie, double pressure_pa) noexcept {
  const auto& t = true_.bogies[bogie];
  if (!std::isnan(t.pressure_stuck_pa)) return t.pressure_stuck_pa;
  return pressure_pa * t.pressure_gain + t.pressure_offset_pa + kPressureNoisePa * noise_();
}

// A bogie unit without targets brakes on its own: the nominal pressure for the
// trainline command, from its own load reading and the preset friction, EP only.
double TrainModel::backup_pressure_pa(std::size_t bogie) const noexcept {
  const auto& car = train_.cars[bogie / kBogiesPerCar];
  const auto& load = train_.load;
  const double fraction = std::clamp((bogie_readings_[bogie].load_pressure_pa - load.air_spring_aw0_pa) /
                                         (load.air_spring_aw3_pa - load.air_spring_aw0_pa), 0.0, 1.2);
  const double mass = 0.5 * (car.tare_mass_kg + fraction * car.aw3_payload_kg) * (1 + car.rotating_mass_factor);
  const double preset = car.motor ? train_.brake.preset_friction_motor : train_.brake.preset_friction_trailer;
  return std::min(train_.max_cylinder_pressure_pa,
                  control::bogie_pressure_pa(train_.brake, preset, mass * target_decel_));
}

void TrainModel::step(const Targets& targets) noexcept {
  const double dt = kStep;
  const bool backup = !targets.fresh;
  const double ed_limit = ed_limit_n(train_, speed_);

  // Traction units: ED follows the request with a lag, within what it can give now.
  for (std::size_t c = 0; c < train_.car_count; ++c) {
    double target = 0;
    if (train_.cars[c].motor && scenario_.ed_enabled && !backup && !ed_tripped_[c]) {
      bool car_slides = false;
      for (std::size_t a = c * kAxlesPerCar; a < (c + 1) * kAxlesPerCar; ++a) car_slides = car_slides || axles_[a].sliding;
      target = car_slides ? 0.0 : std::min(targets.ed_request_n[c], ed_limit);
    }
    ed_achieved_n_[c] += (target - ed_achieved_n_[c]) * ed_lag_gain_;
  }

  double fastest = 0;
  for (std::size_t a = 0; a < train_.bogie_count() * kAxlesPerBogie; ++a) fastest = std::max(fastest, axles_[a].speed_mps);
  wsp_reference_mps_ = std::max(fastest, wsp_reference_mps_ - kWspReferenceDecelMps2 * dt);

  double braking_force = 0;
  const double law = scenario_.friction_preset ? 0.0 : friction_law();
  const double adhesion = scenario_.adhesion_mu(position_);
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) {
    const std::size_t car = b / kBogiesPerCar;
    bool dump = false;
    for (std::size_t k = 0; k < kAxlesPerBogie; ++k) dump = dump || axles_[b * kAxlesPerBogie + k].wsp_dumping;
    const double target = backup ? backup_pressure_pa(b) : targets.pressure_pa[b];
    // The bogie unit's loop sees the pilot pressure through its own transducer.
    cylinders_[b].step(target, transducer_pa(b, cylinders_[b].pilot_pa()), dump);

    // The pads of a car's type, or the scenario's law: once per step, not per bogie.
    const double f = scenario_.friction_preset ? preset_friction_[b] : law * true_.bogies[b].friction_factor;
    const double ep = control::bogie_force_n(true_.bogies[b].equipment, f, cylinders_[b].pressure_pa());
    const double ed = train_.cars[car].motor ? ed_achieved_n_[car] / kBogiesPerCar : 0.0;
    const double demand = (ep + ed) / kAxlesPerBogie;
    const double peak = adhesion * axle_normal_force_n_[car];
    for (std::size_t k = 0; k < kAxlesPerBogie; ++k) {
      Axle& axle = axles_[b * kAxlesPerBogie + k];
      double transmitted = demand;
      if (!axle.sliding && demand > peak) axle.sliding = true;
      if (axle.sliding) {
        transmitted = kKineticAdhesionRatio * peak;
        axle.speed_mps += (transmitted - demand) / axle_rotating_mass_kg_[car] * dt;
        axle.speed_mps = std::clamp(axle.speed_mps, 0.0, speed_);
        if (axle.speed_mps >= speed_ && demand <= peak) axle.sliding = false;
      }
      if (!axle.sliding) axle.speed_mps = std::abs(speed_);  // the wheels turn either way; the tachos see no direction
      braking_force += transmitted;
      if (pulse_sensors_) tachos_[b * kAxlesPerBogie + k].advance(axle.speed_mps * dt, time_ + dt, dt);

      // WSP: dump on slip, reapply when the axle has recovered.
      const double slip = wsp_reference_mps_ - axle.speed_mps;
      if (!axle.wsp_dumping && slip > kWspDumpSlipMps + kWspDumpSlipRatio * wsp_reference_mps_) {
        axle.wsp_dumping = true;
        ++wsp_dumps_;
      } else if (axle.wsp_dumping && slip < kWspReleaseSlipMps) {
        axle.wsp_dumping = false;
      }
    }
  }

  const double v_kmh = std::abs(speed_) * 3.6;
  const double resistance = mass_static_kg_ * kGravity * (davis_.a + davis_.b * v_kmh + davis_.c * v_kmh * v_kmh) / 1000;
  const double slope = scenario_.gradient_per_mille(position_) / 1000;
  const double gradient = mass_static_kg_ * kGravity * slope / std::sqrt(1 + slope * slope);  // sin(atan(slope)), uphill +
  // After the stop the TCMS may ask for traction: the motor cars' effort ramps up.
  traction_n_ = traction_requested() ? std::min(scenario_.traction_n, traction_n_ + kTractionRampNps * dt) : 0.0;
  // Brakes and running resistance oppose the motion, either way; standing,
  // they hold the train as long as gravity and traction do not overcome them.
  const double push = traction_n_ - gradient;
  double accel = 0;
  if (speed_ != 0) accel = (push - std::copysign(braking_force + resistance, speed_)) * decel_per_force_;
  else if (std::abs(push) > braking_force + resistance) accel = (push - std::copysign(braking_force + resistance, push)) * decel_per_force_;
  if (speed_ != 0 || accel != 0) {
    decel_ = -accel;
    double next = speed_ + accel * dt;
    if (speed_ != 0 && (next > 0) != (speed_ > 0)) next = 0;  // it comes to rest within the step
    position_ += 0.5 * (speed_ + next) * dt;
    speed_ = next;
    if (speed_ == 0) decel_ = 0;
  }
  time_ += dt;
  if (speed_ == 0 && std::isnan(first_stop_s_)) {
    first_stop_s_ = time_;
    stop_position_m_ = position_;
  }
  if (time_ >= next_fault_s_) start_faults();
  target_decel_ = demand_released() ? 0.0 : demanded_decel_mps2(scenario_, train_, time_, speed_);
  // A stopped train does not roll: the axles stop with it.
  if (speed_ == 0) {
    for (auto& a : axles_) a.speed_mps = 0, a.sliding = false, a.wsp_dumping = false;
    wsp_reference_mps_ = 0;
  }
  any_sliding_ = false;
  for (std::size_t a = 0; a < train_.bogie_count() * kAxlesPerBogie; ++a)
    any_sliding_ = any_sliding_ || axles_[a].wsp_dumping || axles_[a].sliding;
  if (++steps_since_sample_ == kStepsPerSensorSample) {
    steps_since_sample_ = 0;
    update_sensors();
  }
  if (backup != on_backup_) {
    on_backup_ = backup;
    for (std::size_t b = 0; b < train_.bogie_count(); ++b) bogie_readings_[b].backup_active = backup;
  }
}

bool TrainModel::demand_released() const noexcept {
  return has_stopped() && time_ >= first_stop_s_ + scenario_.release_after_stop_s;
}

bool TrainModel::traction_requested() const noexcept {
  return has_stopped() && time_ >= first_stop_s_ + scenario_.traction_after_stop_s;
}

bool TrainModel::finished() const noexcept { return has_stopped() && time_ >= first_stop_s_ + scenario_.hold_s; }

void TrainModel::update_sensors() noexcept {
  const auto& load = train_.load;
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) {
    auto& r = bogie_readings_[b];
    for (std::size_t k = 0; k < kAxlesPerBogie; ++k) {
      const std::size_t a = b * kAxlesPerBogie + k;
      const auto& axle = axles_[a];
      if (true_.axles[a].tacho_pulses_per_rev > 0) {
        r.axle_speed_mps[k] = tachos_[a].read(time_);
      } else {
        const double v = axle.speed_mps * reading_per_speed_[a];
        r.axle_speed_mps[k] = std::max(0.0, v + (axle.speed_mps > 0 ? kSpeedNoiseMps * noise_() : 0.0));
      }
      r.sliding[k] = axle.wsp_dumping;
    }
    r.cylinder_pressure_pa = std::max(0.0, transducer_pa(b, cylinders_[b].pressure_pa()));
    r.load_pressure_pa = std::max(0.0, load.air_spring_aw0_pa +
                                           true_.bogies[b].reported_load * (load.air_spring_aw3_pa - load.air_spring_aw0_pa) +
                                           kLoadNoisePa * noise_());
  }
  for (std::size_t c = 0; c < train_.car_count; ++c) {
    auto& r = ed_readings_[c];
    const auto& car = true_.cars[c];
    r.fault = car.motor && ed_tripped_[c];
    r.tractive_n = car.motor && motor_cars_ > 0 ? traction_n_ / static_cast<double>(motor_cars_) : 0.0;
    r.achieved_n = car.motor ? std::max(0.0, ed_achieved_n_[c] * car.ed_feedback_gain + kEdNoiseN * noise_()) : 0.0;
    r.available_n = car.motor && scenario_.ed_enabled && !r.fault ? ed_limit_n(train_, speed_) : 0.0;
    if (r.available_n > 0 && car.ed_available_noise_n > 0)
      r.available_n = std::max(0.0, r.available_n + car.ed_available_noise_n * noise_());
  }
}

std::uint32_t TrainModel::valve_actions() const noexcept {
  std::uint32_t n = 0;
  for (std::size_t b = 0; b < train_.bogie_count(); ++b) n += cylinders_[b].valve_actions();
  return n;
}

}  // namespace brake::plant
