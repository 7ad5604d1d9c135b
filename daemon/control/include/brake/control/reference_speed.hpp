#pragma once
// The train's reference speed from its axle speeds. While braking a sliding
// axle reads low, so: prefer axles not flagged sliding, take the fastest of
// them, and never let the reference fall (or rise) faster than a train can.
#include <span>

#include "brake/control/train_config.hpp"

namespace brake::control {

struct AxleReading {
  double speed_mps;
  bool sliding;
};

class ReferenceSpeed {
 public:
  ReferenceSpeed(double decel_limit_mps2, double accel_limit_mps2, double tau_s) noexcept
      : decel_limit_(decel_limit_mps2), accel_limit_(accel_limit_mps2), tau_(tau_s) {}

  // Returns false (and holds the reference) when no reading is given.
  bool update(std::span<const AxleReading> axles, double dt_s) noexcept;
  double speed_mps() const noexcept { return speed_; }
  // Low-pass filtered -dv/dt of the reference, for the status and the PI mode.
  double decel_mps2() const noexcept { return decel_; }
  // The reference is a rolling axle's speed: not carried on through a slide
  // of every axle, nor held to its limits (an axle that creeps into a slide,
  // the reference catching up after one) further than a phonic wheel's
  // jitter moves the fastest axle in a period (some 5 cm/s on a fleet train).
  static constexpr double kTrackingToleranceMps = 0.1;
  // Below its sensors' resolution the reference falls at least this fast, so
  // that a train that was not seen to decelerate is not held moving for long.
  static constexpr double kBlindDecelMps2 = 0.1;
  bool tracking() const noexcept { return tracking_; }

 private:
  double decel_limit_;
  double accel_limit_;
  double tau_;
  double speed_ = 0;
  double decel_ = 0;
  bool initialised_ = false;
  bool tracking_ = false;
};

}  // namespace brake::control
