#pragma once
// The train's deceleration as a gain on the nominal one plus a disturbance,
//   a = k * u + d,     u = F_B_nom / M_nom (from measured pressures and ED feedback),
// estimated with a Kalman filter over x = [k, d]. k holds what scales with
// the brake force (pad friction, mass, rigging, transducer gain), d what does
// not (gradient, running resistance). The paper's beta lumps both: for a
// multiplicative error its correction is right at one brake level only, and
// the dead zone then holds a residual. Both sides are low-passed alike at
// lambda so that a is never differentiated from speed noise (as the paper's
// Eq. 9 does), which makes d enter through 1 - exp(-lambda t):
//   y = lambda (v_f - v) = k * u_f + d * (1 - exp(-lambda t)).
// k and d are random walks: k slow (friction with speed), d faster (a
// gradient that changes). The filter starts from one noisy speed sample, and
// the train's deceleration before the brake is not known: that start fades
// as exp(-lambda t) and is a third, nuisance state c,
//   y = k * u_f + d * (1 - exp(-lambda t)) + c * exp(-lambda t),
// so that it cannot pass for a disturbance while d's regressor is still small.
// A gradient that ramps is trailed by a random walk: d moves at a rate r, a
// random walk of its own, and the filter's memory lags it by r times the
// memory's mean age m (m -> 1/lambda), a fourth regressor:
//   y = k * u_f + d * (1 - exp(-lambda t)) + c * exp(-lambda t) - r * m.
// ED and EP are not wrong alike: pad friction scales EP alone, a traction
// unit's feedback gain ED alone, the mass both. So ED has a gain of its own,
// k + e, a fifth state with u_ed (ED's part of u) as its regressor:
//   y = k * u_f + e * u_ed_f + d * (1 - exp(-lambda t)) + ...
// e is learnt where ED's share of the brake changes, mostly in the build-up
// (ED is there before EP), so that the hand-over to EP does not find a gain
// that was ED's.
// Eigen's fixed-size matrices: no heap. Pure.
#include <limits>

#include <Eigen/Core>

namespace brake::control {

struct GainDisturbanceConfig {
  double lambda_per_s = 3.5;         // the filter on both sides
  double gain_walk_per_sqrt_s = 0.01;
  double disturbance_walk_mps2_per_sqrt_s = 0.05;
  // The speed's noise as the estimate weighs it: y = lambda (v_f - v)
  // carries it times lambda, so that a faster filter is not trusted more.
  // Two parts added in variance: what the model leaves unexplained
  // (model_noise_mps), and a share of the noise the speed reading is
  // measured to have per sample (speed_noise.hpp), so that the estimate
  // trusts each train's sensors as far as they deserve. With the share a
  // fleet train's 90-tooth phonic wheels (0.018 m/s a sample) come to the
  // 0.01 m/s the estimate was tuned with, and a bench's ideal sensors
  // (0.001 m/s) to the model's part alone. Until the reading's noise is
  // measured, speed_noise_mps stands for both: a fleet train's.
  double model_noise_mps = 0.007;
  double speed_noise_share = 0.4;
  double speed_noise_mps = 0.01;
  double initial_gain_sd = 0.3;
  double initial_disturbance_sd_mps2 = 0.3;
  double initial_start_sd_mps2 = 0.1;  // c: one speed sample's noise through lambda, the deceleration before
  double rate_walk_mps3_per_sqrt_s = 0.02;
  double initial_rate_sd_mps3 = 0.01;
  // ED's gain k + e: its spread (a traction unit's feedback, the mass), and
  // its covariance with EP's as a standard deviation (the mass: a load
  // reading's error scales both). e walks as k does.
  double initial_ed_gain_sd = 0.1;
  double initial_shared_gain_sd = 0.1;
};

// An estimate of k, ED's gain and d, and the nominal deceleration that gives
// a target by it when ED gives ed_share of that nominal deceleration.
struct GainDisturbance {
  double gain = 1, disturbance_mps2 = 0, ed_gain = 1;
  double gain_at(double ed_share) const noexcept { return gain + (ed_gain - gain) * ed_share; }
  double nominal_for(double target_mps2, double ed_share = 0) const noexcept {
    return (target_mps2 - disturbance_mps2) / gain_at(ed_share);
  }
};

class GainDisturbanceEstimator {
 public:
  GainDisturbanceEstimator(const GainDisturbanceConfig& config, double period_s) noexcept;
  // Braking starts: the train runs at `speed` under nominal deceleration u (ED's
  // part of it ed_decel); k = 1, d = disturbance (0: not known), e = 0 with the initial uncertainty.
  void reset(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2 = 0,
             double disturbance_mps2 = 0) noexcept;
  // One period: the train's speed, its nominal deceleration u and ED's part of
  // it (0 without ED); dt_s may span a gap.
  // Without `learn` (an axle slides: the rail, not the cylinders, sets the force)
  // the estimate holds; after a pause as long as the filters' memory they
  // start afresh once it learns again.
  // speed_sd_mps: the speed reading's measured noise per sample; nan while unknown.
  void update(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2, double dt_s,
              bool learn = true, double speed_sd_mps = std::numeric_limits<double>::quiet_NaN()) noexcept;

  // From now on d moves by its random walk alone (after a slide: the rail sets the deceleration, and
  // what d does between slides is the wheels recovering, not a gradient's rate).
  void hold_rate() noexcept;
  // Back to an earlier estimate (what was learnt since is not the train's);
  // the filters start afresh when it learns again.
  void roll_back(const GainDisturbanceEstimator& earlier) noexcept;

  double gain() const noexcept { return x_(0); }
  double ed_gain() const noexcept { return x_(0) + x_(4); }
  double disturbance_mps2() const noexcept { return x_(1); }
  // The estimate within bounds it may be believed in (a failed sensor cannot make k tiny).
  GainDisturbance bounded(double gain_lo, double gain_hi, double disturbance_limit_mps2) const noexcept;
  // The standard deviation of the nominal deceleration that gives `target` by the estimate.
  double command_sd(double target_mps2, double ed_share = 0) const noexcept;

 private:
  void restart_filters(double speed_mps, double nominal_decel_mps2, double ed_decel_mps2) noexcept;
  // A state back to 0 with this prior, uncorrelated with the others.
  void forget(int state, double prior_sd) noexcept;

  GainDisturbanceConfig c_;
  using Vector = Eigen::Matrix<double, 5, 1>;
  using Matrix = Eigen::Matrix<double, 5, 5>;
  Vector x_;  // k, d, c, r, e
  Matrix p_;
  bool rate_held_ = false;
  double paused_s_ = 0;  // how long it has not learnt
  double speed_filtered_ = 0, nominal_filtered_ = 0, ed_filtered_ = 0;
  double last_nominal_ = 0, last_ed_ = 0;  // the speed's change over a period is the mean u over it
  double disturbance_regressor_ = 0;  // 1 - exp(-lambda t): how much of d the filter has let through
  double rate_regressor_ = 0;         // the mean age of what the filter holds
};

}  // namespace brake::control
