#pragma once
// How noisy the train's speed reading is, from the reading itself: its
// second difference, v[n+1] - 2 v[n] + v[n-1], carries 6 times the variance
// of a sample's noise and next to nothing of the train (a jerk of 1 m/s^3
// moves it by 0.1 mm/s at 10 ms). A paper bench's ideal sensors and a fleet
// train's 90-tooth phonic wheels differ in it twentyfold, and the adaptive
// mode's estimator should trust each as far as it deserves.

namespace brake::control {

class SpeedNoise {
 public:
  // The mean is over the samples seen until it spans `memory_s`, then an
  // exponential average with that memory.
  SpeedNoise(double period_s, double memory_s) noexcept;
  // One period's speed; without one (no rolling axle, a sliding axle left
  // the mean) the differences start again from the next.
  void update(double speed_mps, bool usable) noexcept;
  // The standard deviation of a sample's noise; nan until a difference is in.
  double sd_mps() const noexcept;

 private:
  double samples_full_;
  double var_sum_ = 0;  // of (second difference)^2 / 6
  double samples_ = 0;
  double last_ = 0, before_ = 0;
  int have_ = 0;  // consecutive usable samples, up to 2
};

}  // namespace brake::control
