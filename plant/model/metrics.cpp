#include "brake/plant/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace brake::plant {

namespace {

// How far a train goes that decelerates exactly as the jerk-limited target
// says, from its own speed: it depends on nothing the real train does, so it
// is integrated once, in steps of 10 ms with the deceleration linear within
// each (exact for a jerk-limited ramp to a constant target).
double ideal_stop_distance_m(const control::TrainConfig& train, const Scenario& s) noexcept {
  constexpr double dt = 0.01;
  const double jerk_step = s.demand == control::Demand::emergency ? 1e9 : train.jerk_limit_mps3 * dt;
  double v = s.initial_speed_mps, a = 0, x = 0;
  for (double t = 0; v > 0 && t < s.time_limit_s; t += dt) {
    const double next = std::clamp(demanded_decel_mps2(s, train, t + dt, v), a - jerk_step, a + jerk_step);
    const double dv = 0.5 * (a + next) * dt;
    if (dv >= v) return x + v * v / (2 * std::max(0.5 * (a + next), 1e-9));  // stops within this step
    x += v * dt - (a / 2 + (next - a) / 6) * dt * dt;
    v -= dv;
    a = next;
  }
  return x;
}

}  // namespace

MetricsRecorder::MetricsRecorder(const control::TrainConfig& train, const Scenario& scenario) noexcept
    : jerk_step_(scenario.demand == control::Demand::emergency ? 1e9 : train.jerk_limit_mps3 * TrainModel::kStep),
      ideal_stop_distance_m_(ideal_stop_distance_m(train, scenario)) {}

double MetricsRecorder::jerk_limited(double previous, double target) const noexcept {
  return std::clamp(target, previous - jerk_step_, previous + jerk_step_);
}

void MetricsRecorder::sample(const TrainModel& train) noexcept {
  const double t = train.time_s();
  if (train.has_stopped()) {
    const double moved = train.position_m() - train.stop_position_m();
    if (!train.traction_requested()) held_drift_m_ = std::max(held_drift_m_, std::abs(moved));
    rolled_back_m_ = std::max(rolled_back_m_, -moved);
    return;
  }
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
  m.stopped = train.has_stopped();
  m.stop_distance_m = m.stopped ? train.stop_position_m() : train.position_m();
  m.stop_time_s = m.stopped ? train.first_stop_s() : train.time_s();
  m.slide_time_s = slide_s_;
  m.wsp_dumps = train.wsp_dumps();
  m.held_drift_m = held_drift_m_;
  m.rolled_back_m = rolled_back_m_;
  m.end_speed_mps = train.speed_mps();
  m.stop_distance_error_m = m.stop_distance_m - ideal_stop_distance_m_;
  m.stop_distance_error_pct = ideal_stop_distance_m_ > 0 ? 100 * m.stop_distance_error_m / ideal_stop_distance_m_ : 0.0;
  return m;
}

}  // namespace brake::plant
