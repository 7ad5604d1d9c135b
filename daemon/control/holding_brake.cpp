#include "brake/control/holding_brake.hpp"

#include <cmath>
#include <limits>

namespace brake::control {

void HoldingBrake::update(const Inputs& in) noexcept {
  if (!holding_ && in.braking && in.speed_mps < c_.speed_mps) {
    holding_ = true;
    at_rest_ = false;
    pressure_due_ = false;
    rest_in_s_ = in.decel_mps2 > 0 ? in.speed_mps / in.decel_mps2 : 0.0;
  }
  if (!holding_) {
    pressure_due_ = false;
    return;
  }
  rest_in_s_ -= dt_;
  pressure_due_ = pressure_due_ || !in.braking || in.speed_mps <= 0 || rest_in_s_ <= lead_s(in);
  // Once at rest, a held train that moves is rolling back. At rest below half
  // the roll-back speed: a train that still slows through that speed is not
  // moving again when its reading's noise crosses it.
  if (in.speed_mps <= 0.5 * c_.rollback_mps) at_rest_ = true;
  else if (at_rest_ && in.speed_mps > c_.rollback_mps) rollback_ = true;
  if (!in.traction_requested) {
    requested_s_ = 0;
    return;
  }
  // The driver acts: the train may move now, and a roll-back is his.
  rollback_ = false;
  at_rest_ = false;
  requested_s_ += dt_;
  if (in.braking) return;  // a brake demand still stands: traction waits for its release
  if (in.tractive_n >= in.needed_n || requested_s_ >= c_.release_time_s) holding_ = false;
}

double HoldingBrake::lead_s(const Inputs& in) const noexcept {
  const double friction = in.friction_decel_mps2;
  if (friction >= kHoldingShare * in.decel_mps2) return 0;
  // What the cylinders must add by rest: the gradient's pull (what the train
  // slows at beyond that brake) with a fifth to spare, less that brake.
  const double lacking = kGainMargin * (in.decel_mps2 - friction) - friction;
  const double room = in.holding_decel_mps2 - friction;
  if (lacking <= 0) return dead_time_s_;
  if (lacking >= room) return std::numeric_limits<double>::infinity();
  return dead_time_s_ - 2 * tau_s_ * std::log(1 - lacking / room);
}

}  // namespace brake::control
