#pragma once
// What the train really is: the EBCU's configured train with the scenario's
// [actual] deviations and, drawn from its seed, its [variation] scatter. The
// plant runs on this; the gateway only ever sees the configuration.
#include <array>
#include <cstdint>
#include <limits>

#include "brake/control/train_config.hpp"
#include "brake/plant/brake_cylinder.hpp"
#include "brake/plant/scenario.hpp"

namespace brake::plant {

inline constexpr double kNeverS = std::numeric_limits<double>::infinity();
// The wheel the bogie units convert their pulses with (a B-type metro's new wheel).
inline constexpr double kNominalWheelDiameterM = 0.84;
// A fault drawn by [variation] starts at a time uniform over this much of the brake.
inline constexpr double kVariationFaultWindowS = 20.0;

struct TrueCar {
  bool motor = false;
  double mass_kg = 0;  // static
  double rotating_mass_factor = 0;
  double ed_feedback_gain = 1;
  double ed_available_noise_n = 0;
  double ed_trip_at_s = kNeverS;
};

struct TrueBogie {
  control::BrakeEquipment equipment;  // area, spring, efficiency as built
  double friction_factor = 1;
  CylinderParams cylinder;
  double leak_per_s = 0;
  double leak_at_s = 0;
  double cut_out_at_s = kNeverS;
  double pressure_gain = 1;       // of its transducer, everything included
  double pressure_offset_pa = 0;
  double pressure_stuck_pa = std::numeric_limits<double>::quiet_NaN();  // NaN: not stuck
  double reported_load = 1;       // what its air spring reads, fraction of the AW3 payload
};

struct TrueAxle {
  double wheel_diameter_factor = 1;
  int tacho_pulses_per_rev = 0;   // 0: ideal sensor with Gaussian noise
  double tacho_timeout_s = 0.1;
};

struct TrueTrain {
  std::size_t car_count = 0;
  std::array<TrueCar, control::kMaxCars> cars{};
  std::array<TrueBogie, control::kMaxBogies> bogies{};
  std::array<TrueAxle, control::kMaxBogies * control::kAxlesPerBogie> axles{};
  std::uint64_t tacho_seed = 0;  // the phonic wheels' tooth errors, per seed
};

// Throws ScenarioError "FILE:LINE: actual.KEY: ..." when a per-element list
// does not fit the train (too many or too few values).
TrueTrain make_true_train(const control::TrainConfig& ebcu, const Scenario& scenario);

}  // namespace brake::plant
