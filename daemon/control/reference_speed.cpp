#include "brake/control/reference_speed.hpp"

#include <algorithm>
#include <cmath>

namespace brake::control {

bool ReferenceSpeed::update(std::span<const AxleReading> axles, double dt_s) noexcept {
  double rolling = -1, any = -1;
  for (const auto& a : axles) {
    if (!std::isfinite(a.speed_mps)) continue;
    any = std::max(any, a.speed_mps);
    if (!a.sliding) rolling = std::max(rolling, a.speed_mps);
  }
  if (any < 0) return false;  // hold: no information this period
  // With every axle sliding no reading is the train's speed: carry on with the
  // deceleration seen before the slide.
  const double raw = rolling >= 0 ? rolling : (initialised_ ? speed_ - decel_ * dt_s : any);
  if (!initialised_) {
    speed_ = raw;
    initialised_ = true;
    return true;
  }
  const double next = std::clamp(raw, speed_ - decel_limit_ * dt_s, speed_ + accel_limit_ * dt_s);
  tracking_ = rolling >= 0 && std::abs(next - raw) <= kTrackingToleranceMps;
  const double instant = (speed_ - next) / dt_s;
  if (rolling >= 0) decel_ += (instant - decel_) * (1.0 - std::exp(-dt_s / tau_));
  speed_ = std::max(0.0, next);
  return true;
}

}  // namespace brake::control
