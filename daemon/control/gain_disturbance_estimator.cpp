#include "brake/control/gain_disturbance_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace brake::control {

GainDisturbanceEstimator::GainDisturbanceEstimator(const GainDisturbanceConfig& config, double) noexcept
    : c_(config) {
  reset(0, 0);
}

void GainDisturbanceEstimator::reset(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2,
                                     double disturbance_mps2) noexcept {
  x_ << 1.0, disturbance_mps2, 0.0, 0.0, 0.0;
  const double var_k = c_.initial_gain_sd * c_.initial_gain_sd;
  const double var_ed = c_.initial_ed_gain_sd * c_.initial_ed_gain_sd;
  const double shared = c_.initial_shared_gain_sd * c_.initial_shared_gain_sd;  // cov(k, k + e)
  p_ = Vector(var_k, c_.initial_disturbance_sd_mps2 * c_.initial_disturbance_sd_mps2,
              c_.initial_start_sd_mps2 * c_.initial_start_sd_mps2, c_.initial_rate_sd_mps3 * c_.initial_rate_sd_mps3,
              var_ed + var_k - 2 * shared)
           .asDiagonal();
  p_(0, 4) = p_(4, 0) = shared - var_k;
  rate_held_ = false;
  restart_filters(speed_mps, nominal_decel_mps2, ed_decel_mps2);
}

void GainDisturbanceEstimator::restart_filters(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2) noexcept {
  speed_filtered_ = speed_mps;
  nominal_filtered_ = ed_filtered_ = 0;
  disturbance_regressor_ = 0;
  rate_regressor_ = 0;
  last_nominal_ = nominal_decel_mps2;
  last_ed_ = ed_decel_mps2;
  paused_s_ = 0;
}

void GainDisturbanceEstimator::update(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2, double dt_s,
                                      bool learn, double speed_sd_mps) noexcept {
  if (!(dt_s > 0) || !std::isfinite(speed_mps) || !std::isfinite(nominal_decel_mps2) || !std::isfinite(ed_decel_mps2))
    return;
  if (learn && paused_s_ >= 1 / c_.lambda_per_s) {
    // After a pause as long as the filters' memory (a slide) they start
    // afresh, as at the brake's start: what they held of it is the rail's,
    // and it would read as a weak train or a downhill line.
    restart_filters(speed_mps, nominal_decel_mps2, ed_decel_mps2);
    forget(2, c_.initial_start_sd_mps2);
    return;
  }
  paused_s_ = learn ? 0.0 : paused_s_ + dt_s;
  // One recursion for all three, x += g (input - x), so that they stay alike:
  // the speed's lag behind its filter, scaled to the filtered deceleration,
  // follows y += g (a - y) exactly when a is the mean deceleration over the step.
  const double g = 1 - std::exp(-c_.lambda_per_s * dt_s);
  speed_filtered_ += (speed_mps - speed_filtered_) * g;
  nominal_filtered_ += (0.5 * (last_nominal_ + nominal_decel_mps2) - nominal_filtered_) * g;
  last_nominal_ = nominal_decel_mps2;
  ed_filtered_ += (0.5 * (last_ed_ + ed_decel_mps2) - ed_filtered_) * g;
  last_ed_ = ed_decel_mps2;
  disturbance_regressor_ += (1 - disturbance_regressor_) * g;
  // d moving at r for the filter's memory leaves it r times the memory's mean age behind.
  rate_regressor_ += (disturbance_regressor_ / c_.lambda_per_s - rate_regressor_) * g;
  // Predict: the parameters wander, d at its rate while it is learnt.
  if (learn) {
    Matrix f = Matrix::Identity();
    f(1, 3) = dt_s;
    x_ = f * x_;
    p_ = f * p_ * f.transpose();
  }
  p_(0, 0) += c_.gain_walk_per_sqrt_s * c_.gain_walk_per_sqrt_s * dt_s;
  p_(1, 1) += c_.disturbance_walk_mps2_per_sqrt_s * c_.disturbance_walk_mps2_per_sqrt_s * dt_s;
  if (!rate_held_) p_(3, 3) += c_.rate_walk_mps3_per_sqrt_s * c_.rate_walk_mps3_per_sqrt_s * dt_s;
  p_(4, 4) += c_.gain_walk_per_sqrt_s * c_.gain_walk_per_sqrt_s * dt_s;
  if (!learn) return;
  const double y = (speed_filtered_ - speed_mps) * g / ((1 - g) * dt_s);
  Eigen::Matrix<double, 1, 5> h;
  h << nominal_filtered_, disturbance_regressor_, 1 - disturbance_regressor_, -rate_regressor_, ed_filtered_;
  // Correct with this period's filtered deceleration.
  const double noise_mps = std::isfinite(speed_sd_mps)
                               ? std::hypot(c_.model_noise_mps, c_.speed_noise_share * speed_sd_mps)
                               : c_.speed_noise_mps;
  const double noise_mps2 = c_.lambda_per_s * noise_mps;
  const double s = (h * p_ * h.transpose())(0, 0) + noise_mps2 * noise_mps2;
  const Vector k = p_ * h.transpose() / s;
  x_ += k * (y - (h * x_)(0, 0));
  p_ = (Matrix::Identity() - k * h) * p_;
  p_ = 0.5 * (p_ + p_.transpose());  // keep it symmetric against rounding
}

void GainDisturbanceEstimator::hold_rate() noexcept {
  forget(3, 0);
  rate_held_ = true;
}

void GainDisturbanceEstimator::roll_back(const GainDisturbanceEstimator& earlier) noexcept {
  x_ = earlier.x_;
  p_ = earlier.p_;
  rate_held_ = earlier.rate_held_;
  paused_s_ = std::max(paused_s_, 1 / c_.lambda_per_s);
}

void GainDisturbanceEstimator::forget(int state, double prior_sd) noexcept {
  x_(state) = 0;
  p_.row(state).setZero();
  p_.col(state).setZero();
  p_(state, state) = prior_sd * prior_sd;
}

GainDisturbance GainDisturbanceEstimator::bounded(double gain_lo, double gain_hi,
                                                  double disturbance_limit_mps2) const noexcept {
  return {std::clamp(x_(0), gain_lo, gain_hi), std::clamp(x_(1), -disturbance_limit_mps2, disturbance_limit_mps2),
          std::clamp(ed_gain(), gain_lo, gain_hi)};
}

double GainDisturbanceEstimator::command_sd(double target_mps2, double ed_share) const noexcept {
  const GainDisturbance now{x_(0), x_(1), ed_gain()};
  const double gain = now.gain_at(ed_share);
  const double nominal = now.nominal_for(target_mps2, ed_share);
  Eigen::Matrix<double, 1, 5> j;  // d nominal / d x
  j << -nominal / gain, -1 / gain, 0, 0, -ed_share * nominal / gain;
  return std::sqrt(std::max(0.0, (j * p_ * j.transpose())(0, 0)));
}

}  // namespace brake::control
