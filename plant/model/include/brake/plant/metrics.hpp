#pragma once
// The paper's figures of merit, from the plant's true state, and what they
// leave out. The paper's: average deceleration difference (actual - target,
// initiation to stop), maximum instantaneous difference from 8 s after
// initiation to stop (signed, largest magnitude), valve actions (Table 4).
// Ours beside them: the same maximum from the end of the build-up (the
// target first reached, or 2 s, whichever comes first), so that the decel
// mode's switch-on at 4 s counts; the stopping distance against an ideal
// train that follows the jerk-limited target exactly from the same
// initiation; and the differences against that jerk-limited target instead
// of the raw command (for ATO's steps). Also stopping distance, time, slide
// time and WSP dumps.
#include <cmath>
#include <cstdint>

#include "brake/plant/train_model.hpp"

namespace brake::plant {

struct Metrics {
  double avg_decel_diff = 0;
  double max_inst_decel_diff = 0;
  double max_inst_decel_diff_after_buildup = 0;
  double avg_decel_diff_jerk_limited = 0;
  double max_inst_decel_diff_jerk_limited = 0;  // after the build-up
  std::uint32_t valve_actions = 0;
  double stop_distance_m = 0;
  double stop_distance_error_m = 0;    // against the ideal train: positive is longer
  double stop_distance_error_pct = 0;
  double stop_time_s = 0;
  double slide_time_s = 0;
  std::uint32_t wsp_dumps = 0;
  bool stopped = false;
  // The hold phase after the stop (command.hold_s): how far the train moved
  // before traction was asked for, how far it rolled back at worst, its speed at the end.
  double held_drift_m = 0;
  double rolled_back_m = 0;
  double end_speed_mps = 0;
};

class MetricsRecorder {
 public:
  static constexpr double kInstantaneousFromS = 8.0;
  static constexpr double kBuildupAtMostS = 2.0;

  MetricsRecorder(const control::TrainConfig& train, const Scenario& scenario) noexcept;
  // After every plant step.
  void sample(const TrainModel& train) noexcept;
  Metrics result(const TrainModel& train) const noexcept;

 private:
  // The largest magnitude of a signed difference, kept with its sign.
  struct Extreme {
    double abs = 0, signed_value = 0;
    void take(double diff) noexcept {
      if (std::abs(diff) > abs) abs = std::abs(diff), signed_value = diff;
    }
  };
  double jerk_limited(double previous, double target) const noexcept;

  double jerk_step_;  // the jerk limit over one step; unlimited in emergency
  double diff_sum_ = 0, diff_jerk_limited_sum_ = 0;
  long samples_ = 0;
  Extreme from_8s_, after_buildup_, jerk_limited_after_buildup_;
  bool built_up_ = false;
  double jerk_limited_target_ = 0;  // of the real train's speed
  double ideal_stop_distance_m_;
  double slide_s_ = 0;
  double held_drift_m_ = 0, rolled_back_m_ = 0;
};

}  // namespace brake::plant
