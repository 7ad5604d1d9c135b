#include "brake/plant/metrics.hpp"

#include <cmath>

namespace brake::plant {

void MetricsRecorder::sample(const TrainModel& train) noexcept {
  if (train.stopped()) return;
  const double diff = train.decel_mps2() - train.target_decel_mps2();
  diff_sum_ += diff;
  ++samples_;
  if (train.time_s() >= kInstantaneousFromS && std::abs(diff) > max_abs_) {
    max_abs_ = std::abs(diff);
    max_signed_ = diff;
  }
  if (train.any_sliding()) slide_s_ += TrainModel::kStep;
}

Metrics MetricsRecorder::result(const TrainModel& train) const noexcept {
  Metrics m;
  m.avg_decel_diff = samples_ ? diff_sum_ / static_cast<double>(samples_) : 0.0;
  m.max_inst_decel_diff = max_signed_;
  m.valve_actions = train.valve_actions();
  m.stop_distance_m = train.position_m();
  m.stop_time_s = train.time_s();
  m.slide_time_s = slide_s_;
  m.wsp_dumps = train.wsp_dumps();
  m.stopped = train.stopped();
  return m;
}

}  // namespace brake::plant
