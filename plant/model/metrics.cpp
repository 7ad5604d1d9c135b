#include "brake/plant/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace brake::plant {

MetricsRecorder::MetricsRecorder(const control::TrainConfig& train, const Scenario& scenario) noexcept
    : train_(&train),
      scenario_(&scenario),
      jerk_step_(scenario.demand == control::Demand::emergency ? 1e9 : train.jerk_limit_mps3 * TrainModel::kStep) {
  ideal_.speed_mps = scenario.initial_speed_mps;
}

double MetricsRecorder::jerk_limited(double previous, double target) const noexcept {
  return std::clamp(target, previous - jerk_step_, previous + jerk_step_);
}

// One plant step of the ideal train, integrated as the model integrates the real one.
void MetricsRecorder::advance(IdealTrain& ideal, double t) const noexcept {
  if (ideal.speed_mps <= 0) return;
  ideal.decel_mps2 = jerk_limited(ideal.decel_mps2, demanded_decel_mps2(*scenario_, *train_, t, ideal.speed_mps));
  const double next = std::max(0.0, ideal.speed_mps - ideal.decel_mps2 * TrainModel::kStep);
  ideal.distance_m += 0.5 * (ideal.speed_mps + next) * TrainModel::kStep;
  ideal.speed_mps = next;
}

void MetricsRecorder::sample(const TrainModel& train) noexcept {
  const double t = train.time_s();
  advance(ideal_, t);
  if (train.stopped()) return;
  const double target = train.target_decel_mps2();
  jerk_limited_target_ = jerk_limited(jerk_limited_target_, target);
  const double diff = train.decel_mps2() - target;
  const double diff_jerk_limited = train.decel_mps2() - jerk_limited_target_;
  diff_sum_ += diff;
  diff_jerk_limited_sum_ += diff_jerk_limited;
  ++samples_;
  if (t >= kInstantaneousFromS) from_8s_.take(diff);
  built_up_ = built_up_ || t >= kBuildupAtMostS || (target > 0 && train.decel_mps2() >= target);
  if (built_up_) {
    after_buildup_.take(diff);
    jerk_limited_after_buildup_.take(diff_jerk_limited);
  }
  if (train.any_sliding()) slide_s_ += TrainModel::kStep;
}

Metrics MetricsRecorder::result(const TrainModel& train) const noexcept {
  Metrics m;
  const double n = samples_ ? static_cast<double>(samples_) : 1.0;
  m.avg_decel_diff = diff_sum_ / n;
  m.avg_decel_diff_jerk_limited = diff_jerk_limited_sum_ / n;
  m.max_inst_decel_diff = from_8s_.signed_value;
  m.max_inst_decel_diff_after_buildup = after_buildup_.signed_value;
  m.max_inst_decel_diff_jerk_limited = jerk_limited_after_buildup_.signed_value;
  m.valve_actions = train.valve_actions();
  m.stop_distance_m = train.position_m();
  m.stop_time_s = train.time_s();
  m.slide_time_s = slide_s_;
  m.wsp_dumps = train.wsp_dumps();
  m.stopped = train.stopped();
  // The ideal train brakes on where the real one stopped first.
  IdealTrain ideal = ideal_;
  for (double t = train.time_s(); ideal.speed_mps > 0 && t < scenario_->time_limit_s;)
    advance(ideal, t += TrainModel::kStep);
  m.stop_distance_error_m = m.stop_distance_m - ideal.distance_m;
  m.stop_distance_error_pct = ideal.distance_m > 0 ? 100 * m.stop_distance_error_m / ideal.distance_m : 0.0;
  return m;
}

}  // namespace brake::plant
