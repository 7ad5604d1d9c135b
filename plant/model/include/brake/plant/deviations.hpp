#pragma once
// How the real train differs from the EBCU's model, per car, bogie or axle:
// the scenario's [actual] part (a value) and its [variation] part (how much a
// fleet's trains scatter around it, drawn per seed). One table of keys is the
// schema of both; every key defaults to "as the EBCU's model".
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

namespace brake::plant {

enum class Scope : unsigned char { car, bogie, axle };
// What a [variation] value means for the key: a standard deviation of a normal
// scatter, or for a fault the probability per element that it happens.
enum class Scatter : unsigned char { normal, probability, none };

enum class Deviation : unsigned char {
  tare_mass_factor,
  load,                  // actual payload as a fraction of AW3, per car (default: train.load)
  rotating_mass_factor,  // absolute (default: the configured one)
  cylinder_area_factor,
  spring_force_factor,
  efficiency_factor,
  friction_factor,       // on the scenario's pad friction, per bogie
  cylinder_lag_factor,   // on the relay valve and cylinder fill lag
  cylinder_leak_per_s,   // fraction of the cylinder pressure lost per second
  cylinder_leak_at_s,    // time from brake initiation at which the leak starts
  cut_out_at_s,          // the inflate valve does not open any more from this time
  pressure_sensor_gain,  // on sensors.pressure_gain, per bogie
  pressure_sensor_offset_kpa,
  pressure_sensor_stuck_kpa,  // the transducer reads this, whatever the pressure
  load_sensor_error,     // air-spring reading minus the actual load, fraction of AW3
  wheel_diameter_factor, // actual over nominal, per axle: a worn wheel reads fast
  tacho_pulses_per_rev,  // 0: the ideal speed sensor; else pulses, timing and dropouts
  tacho_timeout_ms,      // no pulse for this long: the speed reads 0
  ed_feedback_gain,      // ED reported over achieved, on sensors.ed_feedback_gain, per car
  ed_available_noise_kn, // standard deviation of the reported ED available force
  ed_trip_at_s,          // the motor car's ED trips out (and says so) at this time
  count
};
inline constexpr std::size_t kDeviations = static_cast<std::size_t>(Deviation::count);

struct DeviationKey {
  std::string_view name;  // under [actual] and [variation]
  Scope scope;
  double lo, hi;          // of the value; a variation draw is clamped into it
  Scatter scatter;
  double scatter_hi;      // largest [variation] value
};

inline constexpr std::array<DeviationKey, kDeviations> kDeviationKeys{{
    {"tare_mass_factor", Scope::car, 0.8, 1.25, Scatter::normal, 0.1},
    {"load", Scope::car, 0, 1.2, Scatter::normal, 0.5},
    {"rotating_mass_factor", Scope::car, 0, 0.3, Scatter::normal, 0.05},
    {"cylinder_area_factor", Scope::bogie, 0.7, 1.3, Scatter::normal, 0.1},
    {"spring_force_factor", Scope::bogie, 0, 3, Scatter::normal, 0.5},
    {"efficiency_factor", Scope::bogie, 0.5, 1.1, Scatter::normal, 0.2},
    {"friction_factor", Scope::bogie, 0.3, 2, Scatter::normal, 0.3},
    {"cylinder_lag_factor", Scope::bogie, 0.5, 5, Scatter::normal, 1},
    {"cylinder_leak_per_s", Scope::bogie, 0, 5, Scatter::normal, 1},
    {"cylinder_leak_at_s", Scope::bogie, 0, 3600, Scatter::none, 0},
    {"cut_out_at_s", Scope::bogie, 0, 3600, Scatter::probability, 1},
    {"pressure_sensor_gain", Scope::bogie, 0.5, 1.5, Scatter::normal, 0.2},
    {"pressure_sensor_offset_kpa", Scope::bogie, -100, 100, Scatter::normal, 50},
    {"pressure_sensor_stuck_kpa", Scope::bogie, 0, 1000, Scatter::probability, 1},
    {"load_sensor_error", Scope::bogie, -1.2, 1.2, Scatter::normal, 0.5},
    {"wheel_diameter_factor", Scope::axle, 0.9, 1.02, Scatter::normal, 0.03},
    {"tacho_pulses_per_rev", Scope::axle, 0, 1000, Scatter::none, 0},
    {"tacho_timeout_ms", Scope::axle, 10, 1000, Scatter::none, 0},
    {"ed_feedback_gain", Scope::car, 0.5, 1.5, Scatter::normal, 0.2},
    {"ed_available_noise_kn", Scope::car, 0, 50, Scatter::normal, 10},
    {"ed_trip_at_s", Scope::car, 0, 3600, Scatter::probability, 1},
}};

inline constexpr const DeviationKey& key_of(Deviation d) { return kDeviationKeys[static_cast<std::size_t>(d)]; }

// One key's values: one for every element, or one for all. Elements the file
// leaves out (an inline table of 1-based numbers) are NaN: as the model.
struct PerElement {
  std::vector<double> values;  // empty: not given
  bool sparse = false;         // from { n = value, ... }: fewer values than elements is fine
  int line = 0;                // for errors found once the train's size is known
  bool given() const noexcept { return !values.empty(); }
};

using Deviations = std::array<PerElement, kDeviations>;

}  // namespace brake::plant
