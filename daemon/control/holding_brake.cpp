#include "brake/control/holding_brake.hpp"

namespace brake::control {

void HoldingBrake::update(bool braking, double speed_mps, bool traction_requested, double tractive_n,
                          double needed_n) noexcept {
  if (!holding_ && braking && speed_mps < c_.speed_mps) {
    holding_ = true;
    at_rest_ = false;
  }
  if (!holding_) return;
  // Once at rest, a held train that moves is rolling back.
  if (speed_mps <= c_.rollback_mps) at_rest_ = true;
  else if (at_rest_) rollback_ = true;
  if (!traction_requested) {
    requested_s_ = 0;
    return;
  }
  // The driver acts: the train may move now, and a roll-back is his.
  rollback_ = false;
  at_rest_ = false;
  requested_s_ += dt_;
  if (braking) return;  // a brake demand still stands: traction waits for its release
  if (tractive_n >= needed_n || requested_s_ >= c_.release_time_s) holding_ = false;
}

}  // namespace brake::control
