#include "brake/control/beta_estimator.hpp"

#include <cmath>

namespace brake::control {

void BetaEstimator::reset(double speed_mps, double nominal_decel_mps2) noexcept {
  speed_ = speed_mps;
  nominal_decel_ = nominal_decel_mps2;
  phi_ = lambda_ * speed_mps;
}

double BetaEstimator::update(double speed_mps, double nominal_decel_mps2, double dt_s) noexcept {
  // x' = -l*x + b(t), b linear from b0 to b1 over dt:
  // x1 = e*x0 + b0*(1-e)/l + (b1-b0)/dt * (dt/l - (1-e)/l^2),  e = exp(-l*dt)
  const double l = lambda_;
  const double b0 = l * l * speed_ - l * nominal_decel_;
  const double b1 = l * l * speed_mps - l * nominal_decel_mps2;
  const double e = std::exp(-l * dt_s);
  const double g = (1.0 - e) / l;
  phi_ = e * phi_ + b0 * g + (b1 - b0) / dt_s * (dt_s - g) / l;
  speed_ = speed_mps;
  nominal_decel_ = nominal_decel_mps2;
  return beta_hat();
}

}  // namespace brake::control
