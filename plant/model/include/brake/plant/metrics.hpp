#pragma once
// The paper's figures of merit, from the plant's true state: average
// deceleration difference (actual - target, initiation to stop), maximum
// instantaneous difference from 8 s after initiation to stop (signed, largest
// magnitude), valve actions (Table 4), and stopping distance, time, slide time, WSP dumps.
#include <cstdint>

#include "brake/plant/train_model.hpp"

namespace brake::plant {

struct Metrics {
  double avg_decel_diff = 0;
  double max_inst_decel_diff = 0;
  std::uint32_t valve_actions = 0;
  double stop_distance_m = 0;
  double stop_time_s = 0;
  double slide_time_s = 0;
  std::uint32_t wsp_dumps = 0;
  bool stopped = false;
};

class MetricsRecorder {
 public:
  static constexpr double kInstantaneousFromS = 8.0;
  // After every plant step.
  void sample(const TrainModel& train) noexcept;
  Metrics result(const TrainModel& train) const noexcept;

 private:
  double diff_sum_ = 0;
  long samples_ = 0;
  double max_abs_ = 0, max_signed_ = 0;
  double slide_s_ = 0;
};

}  // namespace brake::plant
