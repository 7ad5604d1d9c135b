#pragma once
// The holding brake: a metro must not roll away at a station. Below the
// holding speed with a brake demand the train is held with a fixed pressure on
// every bogie, and it stays held after the demand is released until traction
// is requested and the traction units report the effort that holds the train
// where it stands (or, failing that report, for the release time after the
// request). A train that moves while held is rolling back: that latches a
// fault and full-service braking until traction is requested. Pure.
// The holding pressure is for the train at rest. Sent as the train slows
// through the holding speed, it would reach the cylinders before rest (some
// 0.4 s at a fifth of full service) and end the stop with a jolt. Where the
// friction brake applied holds the train at rest by itself, it is sent at
// rest by the reference speed (below the phonic wheels' resolution, a
// prediction), or when the demand is released; until it arrives that brake
// holds the train. Where it does not (an uphill does much of the braking),
// it is sent so that by rest the cylinders have made up what that brake
// lacks against the gradient's pull: a dead time ahead of rest, and as long
// again as twice their lag takes to give that (a step this large fills
// slower than their model, the pilot towards the reservoir). Where they
// cannot make it up, on the hold.
#include "brake/control/train_config.hpp"

namespace brake::control {

class HoldingBrake {
 public:
  // cylinder_dead_time_s, cylinder_tau_s: how the cylinders follow what is sent (SupervisionConfig).
  HoldingBrake(const HoldingConfig& config, double period_s, double cylinder_dead_time_s,
               double cylinder_tau_s) noexcept
      : c_(config), dt_(period_s), dead_time_s_(cylinder_dead_time_s), tau_s_(cylinder_tau_s) {}
  struct Inputs {
    bool braking = false;     // a brake demand this period
    double speed_mps = 0;
    double decel_mps2 = 0;    // what the train slows at (above 0: a train not seen to slow is taken to)
    double friction_decel_mps2 = 0;  // of it what the friction brake applied gives
    bool traction_requested = false;
    double tractive_n = 0;    // what the traction units report
    double needed_n = 0;      // the force that holds the train on its gradient
    double holding_decel_mps2 = 0;  // what the holding pressure's friction brake gives the train
  };
  void update(const Inputs& in) noexcept;
  // No speed this period: the hold stays, and a train not known to roll is held with its pressure.
  void without_speed() noexcept { pressure_due_ = holding_; }
  bool holding() const noexcept { return holding_; }
  bool pressure_due() const noexcept { return pressure_due_; }  // send the holding pressure
  bool rollback() const noexcept { return rollback_; }

 private:
  HoldingConfig c_;
  double dt_;
  double dead_time_s_, tau_s_;
  bool holding_ = false;
  bool pressure_due_ = false;
  // Moving, the train slows at brake + gradient; at rest the brake must
  // give the gradient's pull: at least half, and a fifth more for its gain
  // (the pads, the load reading).
  static constexpr double kGainMargin = 1.2;
  static constexpr double kHoldingShare = 0.5 * kGainMargin;
  // When the pressure is sent, ahead of the predicted rest.
  double lead_s(const Inputs& in) const noexcept;
  double rest_in_s_ = 0;    // at the deceleration it was held at: a train that creeps is held by then
  bool rollback_ = false;
  bool at_rest_ = false;    // held and come to rest: from now on, moving is rolling back
  double requested_s_ = 0;  // how long traction has been requested while held
};

}  // namespace brake::control
