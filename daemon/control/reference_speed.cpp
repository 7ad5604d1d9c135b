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
  if (!initialised_) {
    speed_ = rolling >= 0 ? rolling : any;
    initialised_ = true;
    return true;
  }
  // With every axle sliding no reading is the train's speed, and a phonic
  // wheel reads 0 below its resolution (no tooth within its timeout: some
  // 2 km/h for 90 teeth), not only at rest: carry on with the deceleration
  // seen before, and reach 0 when the train would.
  const bool blind = rolling == 0 && speed_ > 0;
  const bool measured = rolling >= 0 && !blind;
  const double carried_decel = blind ? std::max(decel_, kBlindDecelMps2) : decel_;
  const double raw = measured ? rolling : speed_ - carried_decel * dt_s;
  const double next = std::clamp(raw, speed_ - decel_limit_ * dt_s, speed_ + accel_limit_ * dt_s);
  tracking_ = measured && std::abs(next - raw) <= kTrackingToleranceMps;
  const double instant = (speed_ - next) / dt_s;
  if (measured) decel_ += (instant - decel_) * (1.0 - std::exp(-dt_s / tau_));
  speed_ = std::max(0.0, next);
  return true;
}

}  // namespace brake::control
