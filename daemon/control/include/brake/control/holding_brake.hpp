#pragma once
// The holding brake: a metro must not roll away at a station. Below the
// holding speed with a brake demand the train is held with a fixed pressure on
// every bogie, and it stays held after the demand is released until traction
// is requested and the traction units report the effort that holds the train
// where it stands (or, failing that report, for the release time after the
// request). A train that moves while held is rolling back: that latches a
// fault and full-service braking until traction is requested. Pure.
#include "brake/control/train_config.hpp"

namespace brake::control {

class HoldingBrake {
 public:
  HoldingBrake(const HoldingConfig& config, double period_s) noexcept : c_(config), dt_(period_s) {}
  // braking: a brake demand this period. tractive_n: what the traction units
  // report; needed_n: the force that holds the train on its gradient.
  void update(bool braking, double speed_mps, bool traction_requested, double tractive_n, double needed_n) noexcept;
  bool holding() const noexcept { return holding_; }
  bool rollback() const noexcept { return rollback_; }

 private:
  HoldingConfig c_;
  double dt_;
  bool holding_ = false;
  bool rollback_ = false;
  bool at_rest_ = false;    // held and come to rest: from now on, moving is rolling back
  double requested_s_ = 0;  // how long traction has been requested while held
};

}  // namespace brake::control
