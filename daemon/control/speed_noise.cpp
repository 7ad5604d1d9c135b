#include "brake/control/speed_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brake::control {

SpeedNoise::SpeedNoise(double period_s, double memory_s) noexcept : samples_full_(std::max(1.0, memory_s / period_s)) {}

void SpeedNoise::update(double speed_mps, bool usable) noexcept {
  if (!usable || !std::isfinite(speed_mps)) {
    have_ = 0;
    return;
  }
  if (have_ == 2) {
    const double d2 = speed_mps - 2 * last_ + before_;
    // A running mean at first, then an exponential one (as WheelCalibration's ratios).
    samples_ = std::min(samples_ + 1, samples_full_);
    var_sum_ += (d2 * d2 / 6 - var_sum_) / samples_;
  } else {
    ++have_;
  }
  before_ = last_;
  last_ = speed_mps;
}

double SpeedNoise::sd_mps() const noexcept {
  return samples_ > 0 ? std::sqrt(var_sum_) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace brake::control
