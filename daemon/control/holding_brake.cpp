#include "brake/control/holding_brake.hpp"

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
  const bool friction_holds = in.friction_decel_mps2 >= kHoldingShare * in.decel_mps2;
  pressure_due_ = pressure_due_ || !in.braking || !friction_holds || in.speed_mps <= 0 || rest_in_s_ <= 0;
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

}  // namespace brake::control
