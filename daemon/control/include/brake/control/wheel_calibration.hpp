#pragma once
// Each axle's reading over the train's speed, learnt while the wheels roll.
// A bogie unit converts its pulses with the nominal wheel, so a wheel worn
// 3 % reads 3 % fast: uncorrected it would be the fastest axle, hence the
// reference speed, and every other axle would look as if it slid (3 % of
// 140 km/h is more than the slide threshold). The ratio of each axle to the
// median of all is averaged over every period in which every axle rolls
// (none flagged, all within 12 % of the median, above 5 m/s where pulse timing
// is fine), over the last minute of such periods at most; readings are
// divided by it. The caller says when the wheels cannot slip: under traction
// or a real brake force a slipping axle would be learnt as a worn wheel. Only
// relative errors are found: the median wheel is taken as right. Pure.
#include <array>
#include <span>

#include "brake/control/reference_speed.hpp"
#include "brake/control/train_config.hpp"

namespace brake::control {

class WheelCalibration {
 public:
  static constexpr std::size_t kMaxAxles = kMaxBogies * kAxlesPerBogie;
  static constexpr double kMinSpeedMps = 5.0;
  // A new wheel against one at its wear limit (840 against 770 mm) reads 9 % apart.
  static constexpr double kMaxRatioError = 0.12;
  static constexpr double kWindowS = 60.0;
  // Below this braking force per mass no wheel slips on any rail a train runs on (adhesion 0.01 at least).
  static constexpr double kRollingBelowDecelMps2 = 0.1;

  explicit WheelCalibration(double period_s) noexcept;
  // axles[i] is axle i of the train (bogie b's are 2b and 2b + 1); `present`
  // says which have a reading this period. Learns when `rolling` and all are
  // there and agree, then divides each reading by its axle's ratio.
  void correct(std::span<AxleReading> axles, std::span<const bool> present, bool rolling) noexcept;
  double ratio(std::size_t axle) const noexcept { return ratio_[axle]; }

 private:
  double period_s_;
  std::array<double, kMaxAxles> ratio_;
  double samples_ = 0;  // periods learnt from, up to the window
};

}  // namespace brake::control
