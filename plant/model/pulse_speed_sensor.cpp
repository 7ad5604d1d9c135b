#include "brake/plant/pulse_speed_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace brake::plant {
namespace {

// splitmix64: a tooth's error from the wheel's seed and the tooth's number, without a table.
double unit_interval(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

}  // namespace

PulseSpeedSensor::PulseSpeedSensor(int teeth, double nominal_diameter_m, double actual_diameter_m, double timeout_s,
                                   double initial_speed_mps, std::uint64_t seed) noexcept
    : teeth_(teeth),
      nominal_pitch_m_(std::numbers::pi * nominal_diameter_m / teeth),
      actual_pitch_m_(std::numbers::pi * actual_diameter_m / teeth),
      timeout_s_(timeout_s),
      seed_(seed),
      reading_mps_(initial_speed_mps * nominal_diameter_m / actual_diameter_m) {
  next_edge_ = edge_position(next_tooth_);
}

double PulseSpeedSensor::edge_position(long tooth) const noexcept {
  const auto t = static_cast<std::uint64_t>(tooth % teeth_);
  return static_cast<double>(tooth) + kToothError * (2 * unit_interval(seed_ * 1000003u + t) - 1);
}

void PulseSpeedSensor::advance(double distance_m, double t_s, double dt_s) noexcept {
  if (distance_m <= 0) return;
  const double from = pulses_;
  pulses_ += distance_m / actual_pitch_m_;
  while (next_edge_ <= pulses_) {
    // The edge's time within the step, the wheel turning evenly through it.
    last_edge_s_ = t_s - dt_s * (pulses_ - next_edge_) / (pulses_ - from);
    if (std::isnan(window_start_s_)) {
      window_start_s_ = last_edge_s_;  // the first edge after a dropout starts a window
    } else {
      ++edges_;
    }
    next_edge_ = edge_position(++next_tooth_);
  }
}

double PulseSpeedSensor::read(double t_s) noexcept {
  if (edges_ > 0 && last_edge_s_ > window_start_s_) {
    reading_mps_ = edges_ * nominal_pitch_m_ / (last_edge_s_ - window_start_s_);
    window_start_s_ = last_edge_s_;
    edges_ = 0;
  } else if (t_s - last_edge_s_ > timeout_s_) {
    reading_mps_ = 0;
    window_start_s_ = std::nan("");
    edges_ = 0;
  } else if (t_s > last_edge_s_) {
    reading_mps_ = std::min(reading_mps_, nominal_pitch_m_ / (t_s - last_edge_s_));
  }
  return reading_mps_;
}

}  // namespace brake::plant
