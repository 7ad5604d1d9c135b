#pragma once
// The train on the other side of the bus: the paper's test bench as a model.
// Eq. (1) for the train with per-car mass and rotating mass, Davis resistance
// and gradient; per bogie the EP brake of brake_cylinder.hpp driven by the
// bogie unit (with its local backup when targets go stale); per motor car an
// ED brake with lag and a speed-dependent limit; per axle adhesion with slide
// and a wheel-slide-protection unit; sensors with gain error and noise. The
// physics is the true train's (true_train.hpp); the bogie and traction units
// know only the configured train, as the EBCU does.
// Pure: a fixed step, a seeded generator, no clock.
#include <array>
#include <cmath>
#include <limits>

#include "brake/control/train_config.hpp"
#include "brake/plant/brake_cylinder.hpp"
#include "brake/plant/gaussian_noise.hpp"
#include "brake/plant/pulse_speed_sensor.hpp"
#include "brake/plant/scenario.hpp"
#include "brake/plant/true_train.hpp"

namespace brake::plant {

using control::kAxlesPerBogie;
using control::kMaxBogies;
using control::kMaxCars;

struct Targets {
  std::array<double, kMaxBogies> pressure_pa{};
  std::array<double, kMaxCars> ed_request_n{};
  bool fresh = false;  // false: the targets are stale and the bogie units brake on their local backup
};

struct BogieReadings {
  std::array<double, kAxlesPerBogie> axle_speed_mps{};
  std::array<bool, kAxlesPerBogie> sliding{};
  double cylinder_pressure_pa = 0;
  double load_pressure_pa = 0;
  bool backup_active = false;
};

struct EdReadings {
  double achieved_n = 0;
  double available_n = 0;
  bool fault = false;
  double tractive_n = 0;
};

struct Davis {  // running resistance in N per kN of weight, v in km/h (see README)
  double a = 1.5, b = 0.01, c = 0.00012;
};

class TrainModel {
 public:
  static constexpr double kStep = 0.001;
  // The bogie and traction units sample their sensors once per bus period.
  static constexpr int kStepsPerSensorSample = 10;

  // `train` is the configured train; the scenario says what the real one is
  // (make_true_train). Throws ScenarioError where its [actual] does not fit.
  TrainModel(const control::TrainConfig& train, const Scenario& scenario);
  void step(const Targets& targets) noexcept;

  // What the bogie units and traction units would put on the bus now.
  const std::array<BogieReadings, kMaxBogies>& bogie_readings() const noexcept { return bogie_readings_; }
  const std::array<EdReadings, kMaxCars>& ed_readings() const noexcept { return ed_readings_; }

  double time_s() const noexcept { return time_; }
  double speed_mps() const noexcept { return speed_; }
  double position_m() const noexcept { return position_; }
  double decel_mps2() const noexcept { return decel_; }  // true -dv/dt
  bool stopped() const noexcept { return speed_ == 0; }
  // The first standstill has come (the brake run is over); the run itself is
  // over once the scenario's hold phase after it is (command.hold_s).
  bool has_stopped() const noexcept { return !std::isnan(first_stop_s_); }
  bool finished() const noexcept;
  double stop_position_m() const noexcept { return stop_position_m_; }
  double first_stop_s() const noexcept { return first_stop_s_; }
  // What the TCMS does after the stop (scenario command.*_after_stop_s).
  bool demand_released() const noexcept;
  bool traction_requested() const noexcept;
  bool any_sliding() const noexcept { return any_sliding_; }
  std::uint32_t valve_actions() const noexcept;
  std::uint32_t wsp_dumps() const noexcept { return wsp_dumps_; }
  double cylinder_pressure_pa(std::size_t bogie) const noexcept { return cylinders_[bogie].pressure_pa(); }
  // The pad friction of a bogie now: the scenario's law times the bogie's own factor.
  double friction(std::size_t bogie) const noexcept;
  const TrueTrain& true_train() const noexcept { return true_; }
  // The bogies this train has made faulty by now (a transducer stuck, a cut-out
  // begun) and the motor cars whose traction unit has tripped, one bit each:
  // what the gateway's supervision is to find.
  std::uint16_t faulty_bogies() const noexcept;
  std::uint16_t tripped_ed_cars() const noexcept;
  // What the command asks for now, from the true speed and time: the metric's target.
  double target_decel_mps2() const noexcept { return target_decel_; }

 private:
  struct Axle {
    double speed_mps = 0;
    bool sliding = false;  // wheel slower than the train, adhesion exceeded
    bool wsp_dumping = false;
  };
  double backup_pressure_pa(std::size_t bogie) const noexcept;
  double transducer_pa(std::size_t bogie, double pressure_pa) noexcept;
  double friction_law() const noexcept;
  void start_faults() noexcept;
  void update_sensors() noexcept;

  control::TrainConfig train_;
  Scenario scenario_;
  TrueTrain true_;
  Davis davis_;
  // Per car, of each of its axles: the wheel-rail normal force and the rotating mass.
  std::array<double, kMaxCars> axle_normal_force_n_{};
  std::array<double, kMaxCars> axle_rotating_mass_kg_{};
  double mass_equivalent_kg_ = 0;
  double decel_per_force_ = 0;  // 1 / mass_equivalent_kg_: a multiply on every step's critical path
  double mass_static_kg_ = 0;
  std::array<BrakeCylinder, kMaxBogies> cylinders_;
  std::array<double, kMaxBogies> preset_friction_{};  // friction(b) when the pads are the preset's: constant
  std::array<Axle, kMaxBogies * kAxlesPerBogie> axles_{};
  std::array<PulseSpeedSensor, kMaxBogies * kAxlesPerBogie> tachos_{};
  std::array<double, kMaxBogies * kAxlesPerBogie> reading_per_speed_{};  // 1 / wheel diameter factor
  bool pulse_sensors_ = false;  // any axle with a phonic wheel: their per-step bookkeeping
  std::array<double, kMaxCars> ed_achieved_n_{};
  std::array<bool, kMaxCars> ed_tripped_{};
  double next_fault_s_ = 0;  // the earliest fault onset not yet started
  std::array<BogieReadings, kMaxBogies> bogie_readings_{};
  std::array<EdReadings, kMaxCars> ed_readings_{};
  GaussianNoise noise_;
  int steps_since_sample_ = 0;
  double ed_lag_gain_;  // 1 - exp(-kStep / tau) of the traction unit's response
  static constexpr double kTractionRampNps = 100e3;
  double traction_n_ = 0;  // the train's tractive effort now
  std::size_t motor_cars_ = 0;
  double first_stop_s_ = std::numeric_limits<double>::quiet_NaN();
  double stop_position_m_ = 0;
  double time_ = 0, speed_ = 0, position_ = 0, decel_ = 0;
  double target_decel_ = 0;  // demanded_decel_mps2() at time_ and speed_, once per step
  bool any_sliding_ = false;
  double wsp_reference_mps_ = 0;  // the WSP units' train speed: the fastest axle, falling no faster than a train brakes
  bool on_backup_ = false;  // what bogie_readings_ say of backup
  std::uint32_t wsp_dumps_ = 0;
};

}  // namespace brake::plant
