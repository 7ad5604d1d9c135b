#pragma once
// The lumped-disturbance estimator of the paper, Eq. (9)-(10):
//   phi' + lambda*phi = lambda^2*v - lambda*F_B_nom/M_nom,  phi(0) = lambda*v(0)
//   beta_hat = -lambda*v + phi
// i.e. beta = -dv/dt - F_B_nom/M_nom low-pass filtered at lambda, without
// differentiating v. Discretised exactly for inputs that are linear between
// samples (first-order hold): exact for constant deceleration and force, and
// free of the half-sample lag a zero-order hold of v would add.
namespace brake::control {

class BetaEstimator {
 public:
  explicit BetaEstimator(double lambda_per_s) noexcept : lambda_(lambda_per_s) {}

  // Brake initiation: phi = lambda*v, so beta_hat starts at 0.
  void reset(double speed_mps, double nominal_decel_mps2) noexcept;
  // One sample later by dt_s; nominal_decel = F_B_nom / M_nom. Returns beta_hat.
  double update(double speed_mps, double nominal_decel_mps2, double dt_s) noexcept;
  double beta_hat() const noexcept { return -lambda_ * speed_ + phi_; }

 private:
  double lambda_;
  double phi_ = 0;
  double speed_ = 0;
  double nominal_decel_ = 0;
};

}  // namespace brake::control
