#pragma once
// An axle's speed as a bogie unit measures it from a phonic wheel: one pulse
// per tooth, the speed from the edges of the last sample window (so many
// pitches in so much time), converted with the nominal wheel diameter, so a
// worn wheel reads fast. With no edge in a window the reading can only fall
// (at most one pitch over the time since the last edge), and with none for
// the timeout it drops out to 0: a tacho at a few km/h. The teeth are not
// evenly cut (each edge up to 1.7 % of a pitch off, fixed per tooth). Pure.
#include <cstdint>
#include <limits>

namespace brake::plant {

class PulseSpeedSensor {
 public:
  static constexpr double kToothError = 0.017;  // of a pitch, uniform: 1 % standard deviation

  PulseSpeedSensor() = default;
  PulseSpeedSensor(int teeth, double nominal_diameter_m, double actual_diameter_m, double timeout_s,
                   double initial_speed_mps, std::uint64_t seed) noexcept;

  // The wheel rolled `distance_m` during the step of `dt_s` that ends at `t_s`.
  void advance(double distance_m, double t_s, double dt_s) noexcept;
  // The reading at the end of a sample window at `t_s`.
  double read(double t_s) noexcept;

 private:
  double edge_position(long tooth) const noexcept;

  int teeth_ = 0;
  double nominal_pitch_m_ = 0;
  double actual_pitch_m_ = 0;
  double timeout_s_ = 0;
  std::uint64_t seed_ = 0;
  double pulses_ = 0;          // rolled distance in actual pitches
  long next_tooth_ = 1;
  double next_edge_ = 1;       // edge_position(next_tooth_)
  double last_edge_s_ = 0;
  double window_start_s_ = 0;  // the last edge the previous reading used; NaN after a dropout
  int edges_ = 0;              // edges after window_start_s_
  double reading_mps_ = 0;
};

}  // namespace brake::plant
