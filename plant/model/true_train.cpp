#include "brake/plant/true_train.hpp"

#include <algorithm>
#include <cmath>

#include <optional>

#include "brake/plant/gaussian_noise.hpp"

namespace brake::plant {
namespace {

using control::kAxlesPerBogie;
using control::kBogiesPerCar;

const char* element_name(Scope scope) {
  switch (scope) {
    case Scope::car: return "car";
    case Scope::bogie: return "bogie";
    case Scope::axle: return "axle";
  }
  return "?";
}

// The values of one key for one train: [actual] where given (else the
// model's), scattered by [variation] from a stream of the seed's own per key,
// so that giving one key a variation leaves every other key's draws as they were.
class Values {
 public:
  Values(const Scenario& s, std::size_t cars) : s_(s), cars_(cars) {}

  double operator()(Deviation d, std::size_t element, double model) {
    const auto k = static_cast<std::size_t>(d);
    const auto& key = kDeviationKeys[k];
    const auto& given = s_.actual[k];
    double v = model;
    if (given.given()) {
      check(d, given);
      const double x = given.values.size() == 1 && !given.sparse ? given.values[0]
                       : element < given.values.size()        ? given.values[element]
                                                              : std::nan("");
      if (!std::isnan(x)) v = x;
    }
    const auto& scatter = s_.variation[k];
    if (!scatter.given() || scatter.values[0] <= 0) return v;
    auto& draw = stream(k);
    if (key.scatter == Scatter::normal) return std::clamp(v + scatter.values[0] * draw(), key.lo, key.hi);
    // A fault by chance, unless [actual] already sets one (the model has none: never, or not stuck).
    const bool happens = draw.uniform() < scatter.values[0];
    const double when = draw.uniform();
    if (!happens || std::isfinite(v)) return v;
    return d == Deviation::pressure_sensor_stuck_kpa ? when * key.hi : when * kVariationFaultWindowS;
  }

 private:
  std::size_t count(Scope scope) const {
    switch (scope) {
      case Scope::car: return cars_;
      case Scope::bogie: return cars_ * kBogiesPerCar;
      case Scope::axle: return cars_ * kBogiesPerCar * kAxlesPerBogie;
    }
    return 0;
  }

  void check(Deviation d, const PerElement& given) const {
    const auto& key = key_of(d);
    const std::size_t n = count(key.scope);
    const bool fits = given.sparse ? given.values.size() <= n : given.values.size() == 1 || given.values.size() == n;
    if (fits) return;
    const std::string what = element_name(key.scope);
    throw ScenarioError(s_.file + ":" + std::to_string(given.line) + ": actual." + std::string(key.name) + ": " +
                        (given.sparse ? "names " + what + " " + std::to_string(given.values.size())
                                      : std::to_string(given.values.size()) + " values") +
                        " for a train of " + std::to_string(n) + " " + what + "s (give one value, one per " +
                        what + ", or { n = value, ... })");
  }

  GaussianNoise& stream(std::size_t k) {
    if (!streams_[k]) streams_[k].emplace(0xA5A5'0000'0000'0000ull ^ (std::uint64_t{s_.seed} << 8) ^ k);
    return *streams_[k];
  }

  const Scenario& s_;
  std::size_t cars_;
  std::array<std::optional<GaussianNoise>, kDeviations> streams_;
};

}  // namespace

TrueTrain make_true_train(const control::TrainConfig& ebcu, const Scenario& s) {
  TrueTrain t;
  t.car_count = ebcu.car_count;
  t.tacho_seed = 0x7AC0'0000ull ^ s.seed;
  Values value(s, ebcu.car_count);
  using D = Deviation;
  std::array<double, control::kMaxCars> load{};
  for (std::size_t c = 0; c < ebcu.car_count; ++c) {
    const auto& car = ebcu.cars[c];
    auto& tc = t.cars[c];
    tc.motor = car.motor;
    load[c] = value(D::load, c, s.load_fraction);
    tc.mass_kg = car.tare_mass_kg * value(D::tare_mass_factor, c, 1.0) + load[c] * car.aw3_payload_kg;
    tc.rotating_mass_factor = value(D::rotating_mass_factor, c, car.rotating_mass_factor);
    tc.ed_feedback_gain = s.ed_feedback_gain * value(D::ed_feedback_gain, c, 1.0);
    tc.ed_available_noise_n = 1e3 * value(D::ed_available_noise_kn, c, 0.0);
    tc.ed_trip_at_s = value(D::ed_trip_at_s, c, kNeverS);
  }
  for (std::size_t b = 0; b < ebcu.bogie_count(); ++b) {
    auto& tb = t.bogies[b];
    const auto& nominal = ebcu.brake;
    tb.equipment = nominal;
    tb.equipment.cylinder_area_m2 = nominal.cylinder_area_m2 * value(D::cylinder_area_factor, b, 1.0);
    tb.equipment.spring_force_n = nominal.spring_force_n * value(D::spring_force_factor, b, 1.0);
    tb.equipment.efficiency = std::min(1.0, nominal.efficiency * value(D::efficiency_factor, b, 1.0));
    tb.friction_factor = value(D::friction_factor, b, 1.0);
    tb.cylinder.cylinder_tau_s *= value(D::cylinder_lag_factor, b, 1.0);
    tb.leak_per_s = value(D::cylinder_leak_per_s, b, 0.0);
    tb.leak_at_s = value(D::cylinder_leak_at_s, b, 0.0);
    tb.cut_out_at_s = value(D::cut_out_at_s, b, kNeverS);
    tb.pressure_gain = s.pressure_gain * value(D::pressure_sensor_gain, b, 1.0);
    tb.pressure_offset_pa = s.pressure_offset_pa + 1e3 * value(D::pressure_sensor_offset_kpa, b, 0.0);
    tb.pressure_stuck_pa = 1e3 * value(D::pressure_sensor_stuck_kpa, b, std::nan(""));
    const double error = value(D::load_sensor_error, b, 0.0);
    tb.reported_load = s.reported_load_fraction.value_or(load[b / kBogiesPerCar] + error);
  }
  for (std::size_t a = 0; a < ebcu.bogie_count() * kAxlesPerBogie; ++a) {
    auto& ta = t.axles[a];
    ta.wheel_diameter_factor = value(D::wheel_diameter_factor, a, 1.0);
    ta.tacho_pulses_per_rev = static_cast<int>(std::lround(value(D::tacho_pulses_per_rev, a, 0.0)));
    ta.tacho_timeout_s = 1e-3 * value(D::tacho_timeout_ms, a, 50.0);
  }
  return t;
}

}  // namespace brake::plant
