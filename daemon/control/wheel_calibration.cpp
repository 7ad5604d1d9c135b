#include "brake/control/wheel_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace brake::control {

WheelCalibration::WheelCalibration(double period_s) noexcept : period_s_(period_s) { ratio_.fill(1.0); }

void WheelCalibration::correct(std::span<AxleReading> axles, std::span<const bool> present, bool rolling) noexcept {
  const std::size_t n = std::min({axles.size(), present.size(), kMaxAxles});
  if (n >= 2 && rolling) {
    std::array<double, kMaxAxles> sorted{};
    for (std::size_t a = 0; a < n; ++a) {
      sorted[a] = axles[a].speed_mps;
      rolling = rolling && present[a] && !axles[a].sliding && std::isfinite(axles[a].speed_mps);
    }
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + n);
    const double median = sorted[n / 2];
    for (std::size_t a = 0; a < n && rolling; ++a)
      rolling = std::abs(axles[a].speed_mps / median - 1) < kMaxRatioError;
    if (rolling && median > kMinSpeedMps) {
      // A running mean at first, then an exponential one over the window.
      samples_ = std::min(samples_ + 1, kWindowS / period_s_);
      for (std::size_t a = 0; a < n; ++a) ratio_[a] += (axles[a].speed_mps / median - ratio_[a]) / samples_;
    }
  }
  for (std::size_t a = 0; a < n; ++a) axles[a].speed_mps /= ratio_[a];
}

}  // namespace brake::control
