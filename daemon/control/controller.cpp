#include "brake/control/controller.hpp"

#include "brake/control/brake_force.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace brake::control {
namespace {

double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// A gain outside [1/2, 2] is a failed sensor, not a train: the force stays within twice or half the nominal.
constexpr double kGainMin = 0.5, kGainMax = 2.0;

bool believable(const GainDisturbanceEstimator& e) {
  return e.gain() >= kGainMin && e.gain() <= kGainMax && e.ed_gain() >= kGainMin && e.ed_gain() <= kGainMax;
}

}  // namespace

Controller::Controller(const Config& config)
    : config_(config),
      dt_(config.control.period_s),
      estimator_(config.control.lambda_per_s),
      reference_(config.control.reference_decel_limit_mps2, config.control.reference_accel_limit_mps2,
                 config.control.measured_decel_tau_s),
      wheels_(config.control.period_s),
      decel_supervision_(config.supervision, config.control.period_s),
      bogie_supervision_(config.supervision, config.control.period_s),
      load_plausibility_(config.supervision, config.control.period_s),
      holding_(config.holding, config.control.period_s, config.supervision.cylinder_dead_time_s,
               config.supervision.cylinder_tau_s),
      speed_noise_(config.control.period_s, kSpeedNoiseMemoryS),
      cylinder_lead_s_(config.supervision.cylinder_dead_time_s + config.supervision.cylinder_tau_s),
      refill_s_(config.supervision.cylinder_dead_time_s + 3 * config.supervision.cylinder_tau_s),
      ed_lag_gain_(1 - std::exp(-config.control.period_s / config.control.adaptive_ed_lag_s)),
      adaptive_(GainDisturbanceConfig{.lambda_per_s = config.control.adaptive_lambda_per_s}, config.control.period_s),
      adaptive_past_{AdaptivePast{adaptive_, 0}, AdaptivePast{adaptive_, 0}, AdaptivePast{adaptive_, 0},
                     AdaptivePast{adaptive_, 0}},
      mass_estimator_(adaptive_) {
  const auto errors = validate(config);
  if (!errors.empty()) throw std::invalid_argument("invalid configuration: " + errors.front());
  since_bogie_slide_s_.fill(since_slide_s_);
  // Where a computed pressure is not finite, the bogie gets its AW3 full-service pressure.
  const auto& t = config_.train;
  double max_decel = 0;
  for (const auto& p : t.full_service_decel.points()) max_decel = std::max(max_decel, p.y);
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& car = t.cars[b / kBogiesPerCar];
    const double force = 0.5 * (car.tare_mass_kg + car.aw3_payload_kg) * (1 + car.rotating_mass_factor) * max_decel;
    fallback_pressure_pa_[b] = std::min(t.max_cylinder_pressure_pa, bogie_pressure_pa(t.brake, bogie_friction(b), force));
    pmax_force_n_[b] = bogie_force_n(t.brake, bogie_friction(b), t.max_cylinder_pressure_pa);
  }
}

double Controller::bogie_friction(std::size_t bogie) const noexcept {
  const auto& e = config_.train.brake;
  return config_.train.cars[bogie / kBogiesPerCar].motor ? e.preset_friction_motor : e.preset_friction_trailer;
}

// What a failed bogie is taken to give: its reading, but nothing where that
// is more than the band above both its target and what the target should
// have given by now, for its unit exhausts a cylinder below a transducer stuck
// high (nominal stopped 18 % long with one such trailer bogie at full
// service). A cylinder that truly stays above (an exhaust valve stuck) brakes
// more than its share, not less.
double Controller::failed_bogie_pressure_pa(const BogieInput& bogie, std::size_t b) const noexcept {
  const double measured = bogie.pressure_valid ? finite_or(bogie.cylinder_pressure_pa, 0.0) : 0.0;
  const double sent = std::max(out_.target_pressure_pa[b], bogie_supervision_.expected_pa(b));
  return measured > sent + config_.supervision.bogie_band_pa ? 0.0 : measured;
}

Controller::Masses Controller::masses(const Inputs& in, Faults& faults) const noexcept {
  const auto& t = config_.train;
  Masses m;
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& car = t.cars[b / kBogiesPerCar];
    const auto& bogie = in.bogies[b];
    // Loss of a load signal assumes AW3: the braking force must never be short.
    double load = 1.0;
    if (bogie.load_valid && std::isfinite(bogie.load_pressure_pa)) {
      load = (bogie.load_pressure_pa - t.load.air_spring_aw0_pa) / (t.load.air_spring_aw3_pa - t.load.air_spring_aw0_pa);
      load = std::clamp(load, 0.0, 1.2);
    } else {
      faults.load_stale = true;
    }
    m.static_kg[b] = 0.5 * (car.tare_mass_kg + load * car.aw3_payload_kg);
    m.aw3_kg[b] = 0.5 * (car.tare_mass_kg + car.aw3_payload_kg);
    m.static_total_kg += m.static_kg[b];
    m.equivalent_total_kg += m.static_kg[b] * (1 + car.rotating_mass_factor);
  }
  return m;
}

double Controller::commanded_decel(const CommandInput& cmd, double speed) const noexcept {
  const auto& t = config_.train;
  switch (cmd.demand) {
    case Demand::release: return 0;
    case Demand::service: return std::clamp(cmd.service_level, 0.0, 1.0) * t.full_service_decel(speed);
    case Demand::fast: return t.fast_decel_mps2;
    case Demand::emergency: return t.emergency_decel_mps2;
    case Demand::ato: return std::clamp(finite_or(cmd.ato_target_mps2, 0.0), 0.0, t.fast_decel_mps2);
  }
  return 0;
}

double Controller::nominal_force(const Inputs& in, bool& pressures_ok, bool& ed_ok, double& ed_n) const noexcept {
  const auto& t = config_.train;
  double force = 0;
  pressures_ok = true;
  ed_ok = true;
  ed_n = 0;
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& bogie = in.bogies[b];
    if (!bogie.pressure_valid || !std::isfinite(bogie.cylinder_pressure_pa)) {
      pressures_ok = false;
      continue;
    }
    const bool failed = bogie_supervision_.failed()[b];
    force += bogie_force_n(t.brake, bogie_friction(b),
                           failed ? failed_bogie_pressure_pa(bogie, b) : bogie.cylinder_pressure_pa);
  }
  for (std::size_t c = 0; c < t.car_count; ++c) {
    if (!t.cars[c].motor) continue;
    if (!in.ed[c].valid || !std::isfinite(in.ed[c].achieved_n)) {
      ed_ok = false;
      continue;
    }
    ed_n += std::max(0.0, in.ed[c].achieved_n);
  }
  return force + ed_n;
}

// Paper section 4: beta_hat = 0 without command and in emergency; applied only
// after the delay; while any axle slides it may rise or hold, never fall; and
// beta_hat_final moves only when beta_hat leaves the dead zone around it.
double Controller::disturbance_correction(bool braking, bool usable, bool sliding, double speed,
                                          double nominal_decel) noexcept {
  const auto& k = config_.control;
  if (!braking) {
    estimating_ = false;
    braking_time_s_ = 0;
    beta_hat_ = beta_final_ = applied_beta_ = 0;
    return 0;
  }
  // Unusable feedback. A short gap (a late frame) is ridden through: the
  // correction applied before it holds, so that a late frame moves no
  // target, and the estimator later integrates across the gap. Only a loss
  // longer than ride_through_s drops to nominal and restarts it, delay included.
  if (!usable) {
    gap_s_ += dt_;
    if (gap_s_ <= k.ride_through_s) return applied_beta_;
    estimating_ = false;
    beta_hat_ = beta_final_ = applied_beta_ = 0;
    return 0;
  }
  if (!estimating_) {
    estimator_.reset(speed, nominal_decel);
    estimating_ = true;
    braking_time_s_ = 0;
    beta_hat_ = 0;
  } else {
    beta_hat_ = estimator_.update(speed, nominal_decel, dt_ + gap_s_);
    braking_time_s_ += dt_ + gap_s_;
  }
  gap_s_ = 0;
  if (braking_time_s_ < k.delay_s) {
    beta_final_ = 0;
    return 0;
  }
  // Paper 4.2: while an axle slides beta_hat_final may not fall (the controller
  // may not add force). By default it holds as well: the WSP's dump cycles
  // swing the estimate by +-0.8 m/s^2, and letting it rise turns the rule into
  // a peak hold that takes braking away for the whole slide (README).
  double saturated = beta_hat_;
  if (sliding)
    saturated = k.slide_rule == SlideRule::rise_or_hold ? std::max(beta_hat_, beta_final_) : beta_final_;
  if (std::abs(saturated - beta_final_) > k.dead_zone_mps2) beta_final_ = saturated;
  beta_final_ = std::clamp(beta_final_, -k.beta_limit_mps2, k.beta_limit_mps2);
  // Each dead-zone step reaches the cylinders as a ramp: a step moves every
  // bogie's target past the pressure loop's hold band at once, and the valves'
  // switching delay makes the loop overshoot (valve actions, Table 4).
  const double step = k.beta_rate_mps3 > 0 ? k.beta_rate_mps3 * dt_ : k.beta_limit_mps2 * 2;
  applied_beta_ = std::clamp(beta_final_, applied_beta_ - step, applied_beta_ + step);
  return applied_beta_;
}

// The adaptive mode: the force that gives the target by a = k u + d, the
// estimate's gain and disturbance (gain_disturbance_estimator.hpp). The
// paper's rules stay: nothing without a command or in emergency, no added
// force while an axle slides, bounded, a dead zone against valve wear, and
// the same ride-through. It switches on once the command it gives is
// certain (the build-up excites k and d apart), from 0.5 s, and at the
// latest after decel's delay.
double Controller::adaptive_correction(bool braking, bool usable, bool sliding, double speed, double nominal_decel,
                                       double ed_decel, double span_s) noexcept {
  const auto& k = config_.control;
  if (!braking) {
    adaptive_running_ = adaptive_on_ = adaptive_relearning_ = adaptive_slid_ = adaptive_sliding_ = false;
    adaptive_final_ = adaptive_applied_ = 0;
    adaptive_slide_cap_ = k.beta_limit_mps2;
    adaptive_slide_floor_ = -k.beta_limit_mps2;
    adaptive_held_ = {};
    adaptive_since_less_s_ = std::numeric_limits<double>::infinity();
    adaptive_trim_ = 0;
    return 0;
  }
  if (!usable) {
    if (gap_s_ <= k.ride_through_s) return adaptive_applied_;
    adaptive_running_ = adaptive_on_ = adaptive_relearning_ = false;
    adaptive_final_ = adaptive_applied_ = adaptive_trim_ = 0;
    return 0;
  }
  const bool slide_starts = sliding && !adaptive_sliding_;
  adaptive_sliding_ = sliding;
  const double past_every_s = k.adaptive_creep_lookback_s / static_cast<double>(adaptive_past_.size());
  if (!adaptive_running_) {
    adaptive_.reset(speed, nominal_decel, ed_decel, adaptive_relearning_ ? adaptive_restart_d_mps2_ : 0.0);
    adaptive_running_ = true;
    adaptive_time_s_ = 0;
    adaptive_past_.fill({adaptive_, adaptive_final_});
    adaptive_past_due_s_ = past_every_s;
  } else {
    // In a slide the force at the rail is the rail's, not the cylinders':
    // nothing to learn, and what was learnt while the axles crept into it
    // is the rail's too. Nor while the reference speed is no rolling axle's:
    // carried on through a slide of every axle, or catching up after one at
    // its limit, it would read as a train braking too hard or too little.
    if (slide_starts) adaptive_.roll_back(adaptive_past_.front().estimator);
    if (sliding) adaptive_.hold_rate();
    adaptive_.update(speed, nominal_decel, ed_decel, span_s, !sliding && reference_.tracking(),
                     speed_noise_.sd_mps());
    adaptive_time_s_ += span_s;
  }
  // ED's and EP's gains differ: the command is made at ED's present share of the brake.
  const double ed_share = nominal_decel > 0 ? std::clamp(ed_decel / nominal_decel, 0.0, 1.0) : 0.0;
  if (adaptive_time_s_ >= adaptive_past_due_s_) {
    std::shift_left(adaptive_past_.begin(), adaptive_past_.end(), 1);
    adaptive_past_.back() = {adaptive_, adaptive_final_};
    adaptive_past_due_s_ = adaptive_time_s_ + past_every_s;
  }
  // On once the command is certain, and at the latest after decel's delay:
  // a weak train's command stays uncertain in absolute terms (it scales with
  // 1/k^2), and waiting for it would leave the train that needs the most
  // correction with none.
  if (!adaptive_on_ && (adaptive_time_s_ < k.adaptive_min_delay_s ||
                        (adaptive_.command_sd(target_decel_, ed_share) > k.adaptive_settled_sd_mps2 &&
                         adaptive_time_s_ < k.delay_s)))
    return adaptive_relearning_ ? adaptive_applied_ : 0.0;
  const double target = adaptive_target_;
  const GainDisturbance now = adaptive_.bounded(kGainMin, kGainMax, k.beta_limit_mps2);
  // The dead zone is on the estimate, not on the correction: the correction
  // follows the target by the held k and d (the target moves the cylinders
  // anyway). The held estimate moves when the new one asks for less force by
  // the dead zone, or for less by the inner band for a while (a residual that
  // stays); for more force by the inner band at once: within the dead zone
  // the train may brake a little too hard, never too little. Once it has
  // moved to less force, the next move that way within adaptive_inner_time_s
  // needs only the inner band: moves that keep coming the same way are a
  // trend (a rising gradient, a train growing stronger), not the noise the
  // dead zone is for, and in steps of the dead zone the train over-brakes by
  // up to it all along the trend. Only from decel's delay on: in the
  // build-up the estimate still converges, and where the cylinders' model
  // runs ahead of the cylinders that reads as a strong train (followed so, a
  // stop from 20 km/h fell 0.065 m/s^2 short instead of 0.053). Nor once an
  // axle has slid in this application: between slides the wheels recover,
  // which is no trend (as for the estimate's rate).
  const double more = now.nominal_for(target, ed_share) - adaptive_held_.nominal_for(target, ed_share);
  adaptive_drift_s_ = -more > k.adaptive_inner_dead_zone_mps2 ? adaptive_drift_s_ + dt_ : 0.0;
  adaptive_since_less_s_ += dt_;
  const bool trend =
      adaptive_since_less_s_ < k.adaptive_inner_time_s && adaptive_time_s_ >= k.delay_s && !adaptive_slid_;
  const double less_band = trend ? k.adaptive_inner_dead_zone_mps2 : k.adaptive_dead_zone_mps2;
  const bool to_less = -more > less_band;
  const bool to_more = more > k.adaptive_inner_dead_zone_mps2;
  if (!adaptive_on_ || (!sliding && (to_more || to_less || adaptive_drift_s_ >= k.adaptive_inner_time_s))) {
    adaptive_held_ = now;
    adaptive_drift_s_ = 0;
    if (to_less) adaptive_since_less_s_ = 0;
    if (to_more) adaptive_since_less_s_ = std::numeric_limits<double>::infinity();
  }
  // What the train does short of the target that the estimate does not
  // explain: the cylinders delivering less than sent, the lags. Integrated
  // slowly, bounded, and never while an axle slides.
  if (!sliding) {
    const double unexplained = target_decel_ - (now.gain_at(ed_share) * nominal_decel + now.disturbance_mps2);
    adaptive_trim_ = std::clamp(adaptive_trim_ + unexplained * dt_ / k.adaptive_trim_time_s,
                                -k.adaptive_trim_limit_mps2, k.adaptive_trim_limit_mps2);
  }
  adaptive_on_ = true;
  adaptive_relearning_ = false;
  double raw = std::clamp(adaptive_held_.nominal_for(target, ed_share) - target + adaptive_trim_, -k.beta_limit_mps2,
                          k.beta_limit_mps2);
  // As decel's hold rule: no more force into a slide, and no less than before
  // it. And once the rail has slid in this application it is known to be
  // poor: the correction may not add force beyond what it was then, a bound
  // that rises while the axles hold, at half the rate after each further
  // slide: a wet patch is left behind, rail that stays poor soon stops
  // being probed. The slide began before it was flagged, as the axles crept
  // away from the train, and the creep read as a train braking too hard:
  // "before it" is from before the creep (adaptive_creep_lookback_s), and
  // the axles keep creeping between slides, so the correction takes no force
  // away beyond that until no axle has slid for adaptive_creep_release_s:
  // the rail carries the brake again, and that bound falls as the other rises.
  // Each slide sets that bound again (within the other), as each has its creep.
  if (sliding) {
    if (!adaptive_slid_ || slide_starts) {
      adaptive_recovery_mps3_ = adaptive_slid_ ? 0.5 * adaptive_recovery_mps3_ : k.adaptive_slide_recovery_mps3;
      adaptive_slide_floor_ =
          std::max(adaptive_slide_floor_, std::min(adaptive_past_.front().correction_mps2, adaptive_slide_cap_));
    }
    adaptive_slid_ = true;
    raw = std::max(adaptive_final_, adaptive_slide_floor_);
    adaptive_slide_cap_ = std::min(adaptive_slide_cap_, raw);
  } else if (adaptive_slid_) {
    adaptive_slide_cap_ += adaptive_recovery_mps3_ * dt_;
    if (since_slide_s_ >= k.adaptive_creep_release_s) adaptive_slide_floor_ -= adaptive_recovery_mps3_ * dt_;
  }
  if (adaptive_slid_) raw = std::clamp(raw, adaptive_slide_floor_, adaptive_slide_cap_);
  adaptive_final_ = raw;
  const double step = k.adaptive_rate_mps3 * dt_;
  adaptive_applied_ = std::clamp(adaptive_final_, adaptive_applied_ - step, adaptive_applied_ + step);
  return adaptive_applied_;
}

// A bogie failed in this application was in both estimates' u at its
// model's pressure (the mass estimate's: or its reading, where less) until
// then, so what they learnt of k was partly the bogie's. The mass estimate,
// a diagnosis, starts afresh; adaptive's only where its k is no train's
// (outside [1/2, 2]: bounded, it explained too little, d made up the rest,
// and the train stopped 17 % long). Both start from k = 1 and the
// disturbance they had; adaptive's correction holds until the new estimate
// is certain, and its trim stays. A believable estimate keeps learning: the
// shortfall it learnt errs to more force, and restarted, a downhill's
// correction fell while it relearnt (docs/control.md).
void Controller::restart_estimates() noexcept {
  const double limit = config_.control.beta_limit_mps2;
  if (adaptive_running_ && !believable(adaptive_)) {
    adaptive_restart_d_mps2_ = adaptive_.bounded(kGainMin, kGainMax, limit).disturbance_mps2;
    adaptive_relearning_ = adaptive_on_ || adaptive_relearning_;
    adaptive_running_ = adaptive_on_ = false;
  }
  if (mass_estimating_)
    mass_restart_d_mps2_ = mass_estimator_.bounded(kGainMin, kGainMax, limit).disturbance_mps2;
  mass_estimating_ = false;
}

double Controller::implied_mass_ratio(bool braking, bool usable, bool sliding, double nominal_decel, double ed_decel,
                                      double span_s) noexcept {
  if (!braking) {
    mass_estimating_ = false;
    mass_restart_d_mps2_ = 0;
    return mass_ratio_ = 1;
  }
  if (!usable) return mass_ratio_;  // the estimate integrates across the gap
  if (!mass_estimating_) {
    mass_estimator_.reset(rolling_mean_speed_mps_, nominal_decel, ed_decel, mass_restart_d_mps2_);
    mass_estimating_ = true;
    return mass_ratio_;
  }
  mass_estimator_.update(rolling_mean_speed_mps_, nominal_decel, ed_decel, span_s, !sliding && reference_.tracking(),
                         speed_noise_.sd_mps());
  return mass_ratio_ = 1 / mass_estimator_.bounded(kGainMin, kGainMax, config_.control.beta_limit_mps2).gain;
}

// The classic alternative: PI on the deceleration error, integrating only
// after the same delay, clamped, and never winding up into a slide.
double Controller::pi_correction(bool braking, bool sliding, double target, double measured) noexcept {
  const auto& k = config_.control;
  if (!braking || braking_time_s_ < k.delay_s) {
    pi_integral_ = 0;
    return 0;
  }
  const double error = target - measured;
  const double unclamped = k.pi_kp * error + pi_integral_;
  const bool at_limit = std::abs(unclamped) >= k.pi_limit_mps2 && error * unclamped > 0;
  if (!at_limit && !(sliding && error > 0)) pi_integral_ += k.pi_ki * error * dt_;
  pi_integral_ = std::clamp(pi_integral_, -k.pi_limit_mps2, k.pi_limit_mps2);
  return std::clamp(k.pi_kp * error + pi_integral_, -k.pi_limit_mps2, k.pi_limit_mps2);
}

// The watchers of supervision.hpp, fed with this period's inputs and last period's targets.
void Controller::supervise(const Inputs& in, bool braking, bool emergency, bool watched, bool slide_watched,
                           bool corrected_watched, double mass_ratio) noexcept {
  const auto& t = config_.train;
  auto& faults = out_.status.faults;
  // Through a slide only a shortfall (an excess is never watched there: the
  // rail carries no more than it can), and what is measured is given the
  // benefit of its resolution.
  decel_supervision_.update(
      braking, watched || slide_watched, corrected_watched, target_decel_,
      watched ? reference_.decel_mps2() : sliding_decel_.decel_mps2() + SlidingDeceleration::kResolutionMps2);
  std::array<double, kMaxBogies> measured{};
  std::bitset<kMaxBogies> have, dumping, wsp, backup;
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& bogie = in.bogies[b];
    measured[b] = bogie.cylinder_pressure_pa;
    have[b] = bogie.pressure_valid && std::isfinite(bogie.cylinder_pressure_pa);
    // Its own WSP activity, not the train's: a bogie that stops following its
    // target while another bogie's WSP cycles is failed all the same (on poor
    // rail a bogie cut out went unnoticed for the 24 s the others slid).
    dumping[b] = bogie.sliding[0] || bogie.sliding[1];
    wsp[b] = dumping[b] || since_bogie_slide_s_[b] < config_.control.slide_hold_s;
    backup[b] = bogie.backup_active && bogie.speed_valid;
  }
  bogie_supervision_.update(braking, emergency, t.bogie_count(), out_.target_pressure_pa, measured, have, dumping, wsp,
                            backup);
  // The loop's force is no measure of the mass while the train falls short
  // of its target on rail that has slid in this application: it asks for
  // more in vain. (Short with no slide, the reading may well be what is wrong.)
  const double margin = config_.supervision.decel_margin_at(target_decel_);
  const bool short_on_poor_rail = since_slide_s_ < since_initiation_s_ && reference_.decel_mps2() < target_decel_ - margin;
  load_plausibility_.update(corrected_watched && !short_on_poor_rail && config_.control.mode != Mode::nominal &&
                                braking_time_s_ >= config_.control.delay_s,
                            !braking || reference_.speed_mps() < 0.1, mass_ratio);
  faults.decel_shortfall = decel_supervision_.shortfall();
  faults.decel_excess = decel_supervision_.excess();
  faults.load_implausible = load_plausibility_.implausible();
  faults.bogie_fault = bogie_supervision_.failed().any();
  out_.status.decel_error_mps2 = decel_supervision_.error_mps2();
  out_.status.load_ratio = mass_ratio;
  out_.status.failed_bogies = static_cast<std::uint16_t>(bogie_supervision_.failed().to_ulong());
}

// The holding brake: at standstill every bogie keeps at least its holding
// pressure, the fraction of its full-service pressure at its load reading,
// until traction that carries the train takes over.
void Controller::hold(const Inputs& in, bool braking, double speed, bool speed_ok, double friction_decel,
                      const Masses& m) noexcept {
  const auto& t = config_.train;
  if (braking && speed > 1.0 && estimating_) holding_beta_ = beta_hat_;
  double tractive = 0;
  for (std::size_t c = 0; c < t.car_count; ++c)
    if (t.cars[c].motor && in.ed[c].valid) tractive += std::max(0.0, finite_or(in.ed[c].tractive_n, 0.0));
  // What the holding pressure gives the train: the friction brake at that fraction of full service at rest.
  const double holding_decel = t.full_service_decel(0.0) * config_.holding.pressure_fraction;
  // Without a speed the train is not known to stand: it holds nothing new (a
  // hold in place stays, and its roll-back watch waits for the speed).
  if (speed_ok)
    holding_.update({.braking = braking,
                     .speed_mps = speed,
                     .decel_mps2 = std::max(reference_.decel_mps2(), ReferenceSpeed::kBlindDecelMps2),
                     .friction_decel_mps2 = friction_decel,
                     .traction_requested = in.command.valid && in.command.traction_request,
                     .tractive_n = tractive,
                     .needed_n = m.static_total_kg * std::max(0.0, holding_beta_),
                     .holding_decel_mps2 = holding_decel});
  else
    holding_.without_speed();
  hold_floor_pa_.fill(0);
  if (holding_.pressure_due()) {
    for (std::size_t b = 0; b < t.bogie_count(); ++b) {
      const double mass = m.static_kg[b] * (1 + t.cars[b / kBogiesPerCar].rotating_mass_factor);
      hold_floor_pa_[b] = std::min(t.max_cylinder_pressure_pa, bogie_pressure_pa(t.brake, bogie_friction(b), mass * holding_decel));
    }
  }
  out_.status.holding_brake = holding_.holding();
  out_.status.rollback = holding_.rollback();
}

void Controller::blend(const Inputs& in, bool braking, double target_force, const Masses& m, double defended_factor,
                       double speed, bool speed_ok) noexcept {
  const auto& t = config_.train;
  auto& faults = out_.status.faults;
  const bool emergency = out_.emergency;

  // ED first, on motor cars, up to what ED can give at this speed; EP fills
  // whatever ED does not achieve (lag, fade-out, faults). A unit's report of
  // what it can give is taken through the unit's response (adaptive_ed_lag_s),
  // in every mode: the unit follows no faster, and the report's noise would
  // otherwise move ED's request, EP's fill of what ED then achieves, and so
  // every bogie's target from period to period, which the hold band turns
  // into valve actions (a fleet train's service stop: some 1,800 in nominal
  // and decel, 360 so). A unit that can give nothing starts afresh.
  std::array<double, kMaxCars> capability{};
  double capability_total = 0, achieved_total = 0;
  for (std::size_t c = 0; c < t.car_count; ++c) {
    const auto& ed = in.ed[c];
    double& available = ed_available_n_[c];
    const double reported = ed.valid ? std::max(0.0, finite_or(ed.available_n, 0.0)) : 0.0;
    available = reported > 0 && available > 0 ? available + (reported - available) * ed_lag_gain_ : reported;
    if (!t.cars[c].motor || !ed.valid) continue;
    achieved_total += std::max(0.0, finite_or(ed.achieved_n, 0.0));
    if (emergency || ed.fault || !speed_ok) continue;
    capability[c] = std::min(t.ed_capability_per_motor_car(speed), available);
    capability_total += capability[c];
  }
  double ed_total = std::min(target_force, capability_total);
  double ed_ahead = ed_total;  // what ED is sent, before the target's ramp
  // In the adaptive mode EP is sent the target's rising ramp ahead by the
  // cylinders' dead time (adaptive_ep_lead_s): what is sent arrives that
  // late, and without the lead the train trails its target through the
  // build-up by it. Not by the fill lag too: a train stronger than its model
  // would then overshoot before the estimate knows k. None into a slide, nor
  // degraded (nominal); ED, the fast actuator, has a lead of its own below.
  const double ep_ahead_n =
      adaptive_sliding_ || out_.status.degraded ? 0.0 : ep_ahead_mps2_ * m.equivalent_total_kg;
  double ep_total = std::max(0.0, target_force + ep_ahead_n - (emergency ? 0.0 : achieved_total));
  if (config_.control.mode == Mode::adaptive && !emergency && capability_total > 0) {
    // The hand-over planned ahead by the cylinders' dead time and lag: EP is
    // asked now for what ED will not give at the speed the train reaches by
    // the time EP arrives, and ED fills what EP has achieved meanwhile: the
    // lower of the measured pressure and the cylinder's model of what was
    // sent, so that a transducer reading high cannot hold ED back. EP also
    // fills what ED has not achieved of its request yet (its ramp, a trip),
    // but that share does not take ED's request away, or EP would keep it
    // and ED's regeneration be lost. EP that is releasing more slowly than
    // asked (a tenth of the demand over its request) is taken off ED's
    // request: ED is the fast actuator in both directions.
    // EP is sent what ED will not give a dead time on, where what is sent
    // now arrives, plus the cylinders' lag times how fast that grows: a
    // first-order lag follows x + tau x' with x, so EP meets the fade's
    // corners as well as its ramp. Sent what ED will not give a dead time
    // and lag on, which suits a ramp, it would meet the corners a lag early
    // and late, and a steep fade over- and then under-brake by up to 0.37 of
    // its rate times the lag. At the fade's end EP is so asked for a little
    // more than the target for a moment, while its cylinders catch up; not
    // into a slide.
    auto capability_in = [&](double ahead_s) {
      const double later = std::max(0.0, speed - target_decel_ * ahead_s);
      double sum = 0;
      for (std::size_t c = 0; c < t.car_count; ++c)
        sum += capability[c] > 0 ? std::min(capability[c], t.ed_capability_per_motor_car(later)) : 0.0;
      return sum;
    };
    const double dead_s = config_.supervision.cylinder_dead_time_s;
    const double capability_arriving = capability_in(dead_s);
    const double ep_arriving = std::max(0.0, target_force - capability_arriving);
    double ep_lag = config_.supervision.cylinder_tau_s / kPlanStepS *
                    (std::max(0.0, target_force - capability_in(dead_s + kPlanStepS)) - ep_arriving);
    if (adaptive_sliding_) ep_lag = std::min(ep_lag, target_force - ep_arriving);
    const double ep_planned = ep_arriving + ep_lag;
    double ep_achieved = 0;
    for (std::size_t b = 0; b < t.bogie_count(); ++b) {
      const auto& bogie = in.bogies[b];
      if (!bogie.pressure_valid) continue;
      const double measured = bogie_supervision_.failed()[b] ? failed_bogie_pressure_pa(bogie, b)
                                                             : finite_or(bogie.cylinder_pressure_pa, 0.0);
      ep_achieved += bogie_force_n(t.brake, bogie_friction(b), std::min(measured, bogie_supervision_.expected_pa(b)));
    }
    // What ED was asked for last period and has not achieved, beyond a tenth
    // of it (its feedback's noise and gain error, not a lag worth EP's valves).
    const double ed_lagging = std::max(0.0, 0.9 * ed_planned_n_ - achieved_total);
    const double ep_planned_ahead = std::max(0.0, target_force + ep_ahead_n - capability_arriving);  // what ED will not cover of the lead
    ep_total = std::max(0.0, std::min(target_force, ep_arriving + ed_lagging) + ep_planned_ahead - ep_arriving + ep_lag);
    const bool ep_releasing = ep_achieved > ep_total + 0.1 * target_force;
    const double ed_needed = std::max(0.0, target_force - (ep_releasing ? ep_achieved : std::min(ep_achieved, ep_planned)));
    ed_total = std::min(capability_total, ed_needed);
    // ED too follows its request with a lag: where its fade limits it, it is
    // sent what it can give once it has followed, or it trails the fade (two
    // motor cars' 90 kN faded over 7 km/h over-brake by 0.06 m/s^2 so). Less
    // so where EP is short by more than ED may give now (a failed bogie's
    // share on its way to the others): ED's trailing fills some of that, and
    // the lead is gone once the shortfall is the fade over the lag.
    const double ed_later = capability_in(config_.control.adaptive_ed_lag_s);
    ed_ahead = std::min(ed_total, std::clamp(ed_needed - (capability_total - ed_later), ed_later, capability_total));
  }
  // The traction units follow their request with a lag: in the adaptive
  // mode, once its correction is on, ED is sent the target's jerk-limited
  // ramp ahead by that lag, so that it meets the target in step rather than
  // a lag behind (an ATO trim). Only the ramp: the target's slow changes with
  // speed carry the speed's noise, which a derivative would put on ED. The
  // build-up stays the nominal one that the estimator tells k and d apart
  // by; no force is added ahead into a slide. The planner above judges ED by
  // its request without the lead.
  const double ramp_mps3 = adaptive_sliding_ ? std::min(0.0, target_ramp_mps3_) : target_ramp_mps3_;
  double ed_sent = ed_ahead;
  if (config_.control.mode == Mode::adaptive && adaptive_on_ && !emergency)
    ed_sent = std::clamp(ed_ahead + config_.control.adaptive_ed_lag_s * ramp_mps3 * m.equivalent_total_kg, 0.0,
                         capability_total);
  ed_planned_n_ = ed_total;
  for (std::size_t c = 0; c < kMaxCars; ++c)
    out_.ed_request_n[c] = capability_total > 0 ? ed_sent * capability[c] / capability_total : 0.0;

  // EP over bogies in proportion to their load, each within what its adhesion
  // carries beside its ED share and what it gives at p_max; what a bogie
  // cannot take goes to the others. The adhesion limit is drawn for the mass
  // the gateway can defend: the reading, or what the closed loop shows the
  // train brakes as, up to AW3 plus a margin. A low load reading would
  // otherwise cap the very force that makes up for it.
  const std::size_t bogies = t.bogie_count();
  std::array<double, kMaxBogies> force{}, limit{};
  std::array<bool, kMaxBogies> full{};
  double defended_total = 0;
  for (std::size_t b = 0; b < bogies; ++b) {
    const double defended = std::max(m.static_kg[b], std::min(m.static_kg[b] * defended_factor,
                                                              m.aw3_kg[b] * (1 + config_.supervision.load_limit_margin)));
    defended_total += defended;
    limit[b] = std::max(0.0, std::min(t.design_adhesion * defended * kGravity - 0.5 * out_.ed_request_n[b / kBogiesPerCar],
                                      pmax_force_n_[b]));
  }
  out_.status.defended_mass_kg = defended_total;
  auto distribute = [&](double amount) {
    for (std::size_t round = 0; round < bogies && amount > 1e-6; ++round) {
      double open_mass = 0;
      for (std::size_t b = 0; b < bogies; ++b) open_mass += full[b] ? 0.0 : m.static_kg[b];
      if (open_mass <= 0) break;
      const double share = amount;
      amount = 0;
      for (std::size_t b = 0; b < bogies; ++b) {
        if (full[b]) continue;
        force[b] += share * m.static_kg[b] / open_mass;
        if (force[b] >= limit[b]) {
          amount += force[b] - limit[b];
          force[b] = limit[b];
          full[b] = true;
        }
      }
    }
    return amount;  // what no bogie could take
  };
  double remaining = distribute(ep_total);
  // A failed bogie keeps its share (a wrong diagnosis must not release a
  // working brake), and what it does not give by its measured pressure goes
  // to the bogies that work.
  const auto failed = bogie_supervision_.failed();
  if (failed.any()) {
    double missing = 0;
    for (std::size_t b = 0; b < bogies; ++b) {
      if (!failed[b]) continue;
      full[b] = true;
      const double given = bogie_force_n(t.brake, bogie_friction(b), failed_bogie_pressure_pa(in.bogies[b], b));
      missing += std::max(0.0, force[b] - given);
    }
    remaining += distribute(missing);
  }
  if (remaining > 1e-6) faults.output_limited = true;

  // While a brake is asked, the cylinders wait at least at the return
  // spring's pressure, where they give no force yet: the little EP that is
  // left over then moves the target a few kPa inside the bogie unit's hold
  // band instead of between 0 and the spring pressure at every period. It is
  // left over where ED brakes (ED's noise: an ATO stop took 1,170 valve
  // actions, a service stop 200), and where a gradient or the train's
  // resistance gives what is asked and a correction takes the force to 0
  // (pneumatic, uphill at a low level: 786 valve actions, 21 so).
  const bool prefill = braking && target_decel_ > 0 && !emergency;
  const double spring_pa = spring_pressure_pa(t.brake);
  for (std::size_t b = 0; b < kMaxBogies; ++b) {
    double pressure = 0;
    if (b < bogies) {
      pressure = bogie_pressure_pa(t.brake, bogie_friction(b), force[b]);
      if (prefill) pressure = std::max(pressure, spring_pa);
      if (!std::isfinite(pressure)) {
        pressure = fallback_pressure_pa_[b];
        faults.output_limited = true;
      }
      if (pressure > t.max_cylinder_pressure_pa) {
        pressure = t.max_cylinder_pressure_pa;
        faults.output_limited = true;
      }
      pressure = std::max(pressure, hold_floor_pa_[b]);
      if (!emergency) {
        const double step = t.pressure_rate_limit_pa_per_s * dt_;
        const double last = out_.target_pressure_pa[b];
        pressure = std::clamp(pressure, last - step, last + step);
      }
    }
    out_.target_pressure_pa[b] = std::clamp(pressure, 0.0, t.max_cylinder_pressure_pa);
  }
}

void Controller::adopt_correction(double beta_hat_final_mps2) noexcept {
  if (config_.control.mode == Mode::decel)
    beta_final_ = applied_beta_ =
        std::clamp(beta_hat_final_mps2, -config_.control.beta_limit_mps2, config_.control.beta_limit_mps2);
}

void Controller::follow(std::size_t bogie, double target_pressure_pa) noexcept {
  if (bogie < config_.train.bogie_count() && std::isfinite(target_pressure_pa))
    out_.target_pressure_pa[bogie] = std::clamp(target_pressure_pa, 0.0, config_.train.max_cylinder_pressure_pa);
}

const Outputs& Controller::step(const Inputs& in) noexcept {
  const auto& t = config_.train;
  const auto& k = config_.control;
  Status& s = out_.status;
  s.faults = {};

  // Loss of command means brake: a stale command is full-service braking.
  // So is a train that rolled while held, until the driver asks for traction.
  CommandInput cmd = in.command;
  if (!cmd.valid) s.faults.command_stale = true;
  if (!cmd.valid || (holding_.rollback() && !cmd.traction_request)) {
    cmd = {.demand = Demand::service, .service_level = 1.0, .ato_target_mps2 = 0, .emergency_traction = false,
           .traction_request = cmd.valid && cmd.traction_request, .valid = true};
  }

  const Masses m = masses(in, s.faults);
  bool pressures_ok = true, ed_ok = true;
  double nominal_ed_n = 0;
  const double nominal = nominal_force(in, pressures_ok, ed_ok, nominal_ed_n);
  s.faults.pressure_stale = !pressures_ok;
  s.faults.ed_stale = !ed_ok;

  const bool emergency = cmd.demand == Demand::emergency;
  const bool braking = cmd.demand != Demand::release && !cmd.emergency_traction;

  // Every axle's reading, corrected for its wheel's diameter; then the ones there are.
  std::array<AxleReading, kMaxBogies * kAxlesPerBogie> train_axles{}, axles{};
  std::array<bool, kMaxBogies * kAxlesPerBogie> present{};
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& bogie = in.bogies[b];
    if (!bogie.speed_valid) s.faults.speed_stale = true;
    for (std::size_t a = 0; a < kAxlesPerBogie; ++a) {
      train_axles[b * kAxlesPerBogie + a] = {bogie.axle_speed_mps[a], bogie.sliding[a]};
      present[b * kAxlesPerBogie + a] = bogie.speed_valid;
    }
  }
  const std::size_t train_axle_count = t.bogie_count() * kAxlesPerBogie;
  // Wheels can be compared only where none can slip: a brake applied but its
  // force still below what the poorest rail carries (before the cylinders
  // fill). EP's force by the cylinders' model of what was sent, not as
  // measured: none can act before the dead time, and a transducer stuck high
  // would read as a force from the first period and keep the wheels from ever
  // being compared (then a worn wheel is the reference, and every other axle
  // reads as sliding all through the brake).
  double sent_force_n = nominal_ed_n;
  for (std::size_t b = 0; b < t.bogie_count(); ++b)
    sent_force_n += bogie_force_n(t.brake, bogie_friction(b), bogie_supervision_.expected_pa(b));
  const bool rolling = braking && !emergency && pressures_ok && ed_ok &&
                       sent_force_n < WheelCalibration::kRollingBelowDecelMps2 * m.equivalent_total_kg;
  wheels_.correct(std::span(train_axles.data(), train_axle_count), std::span(present.data(), train_axle_count),
                  rolling);
  std::size_t n_axles = 0;
  for (std::size_t a = 0; a < train_axle_count; ++a)
    if (present[a]) axles[n_axles++] = train_axles[a];
  const bool speed_ok = reference_.update(std::span(axles.data(), n_axles), dt_) && !s.faults.speed_stale;
  const double speed = reference_.speed_mps();
  // The EBCU judges the sliding degree of every axle itself (paper 4.2), not
  // only from the WSP flags: an axle well below the reference slides before
  // its WSP unit starts dumping, and then beta_hat must already not fall.
  // But a sliding wheel, with a few hundredths of its share of the train's
  // inertia, reaches its WSP unit's threshold within a fraction of a second:
  // one that stays below the others unflagged for slide_confirm_s is a wheel
  // of another diameter or a sensor, not a slide. Counted as one it would
  // hold the correction off and blind the supervision for the whole brake.
  // That time is summed until the axle has been clear for slide_hold_s: at
  // low speed a phonic wheel's reading dips below the threshold and back
  // from one period to the next. Nor is a dip of a period or two a slide
  // (a window with no edge in it): a sliding wheel stays below for hundreds
  // of ms, and across 32 axles such dips kept a slow stop "sliding" for 5 s.
  // The adaptive mode's estimator reads the train's speed as the mean of its
  // rolling axles: the fastest carries a phonic wheel's jitter whole, and
  // the reference's rate limits clip it unevenly; the mean of n has 1/sqrt(n) of it.
  double rolling_sum_mps = 0;
  std::size_t rolling_axles = 0;
  bool sliding = false;  // an axle flagged, or judged sliding, this period
  std::bitset<kMaxBogies> bogie_sliding;
  for (std::size_t a = 0; a < train_axle_count; ++a) {
    if (!present[a]) continue;
    const AxleReading& axle = train_axles[a];
    const bool slips = speed - axle.speed_mps > k.slide_slip_mps + k.slide_slip_ratio * speed;
    auto& unconfirmed = unconfirmed_slips_[a];
    unconfirmed.below_s = slips ? unconfirmed.below_s + dt_ : 0.0;
    unconfirmed.clear_s = slips || axle.sliding ? 0.0 : unconfirmed.clear_s + dt_;
    if (axle.sliding || unconfirmed.clear_s >= k.slide_hold_s) unconfirmed.slipping_s = 0;
    else if (slips) unconfirmed.slipping_s += dt_;
    const bool slides = axle.sliding || (slips && unconfirmed.below_s > kSlipQualifyS - 0.5 * dt_ &&
                                         unconfirmed.slipping_s < k.slide_confirm_s);
    sliding = sliding || slides;
    if (slides) bogie_sliding.set(a / kAxlesPerBogie);
    if (!slips && !axle.sliding) {
      rolling_sum_mps += axle.speed_mps;
      ++rolling_axles;
    }
  }
  rolling_mean_speed_mps_ = rolling_axles > 0 ? rolling_sum_mps / static_cast<double>(rolling_axles) : speed;
  // Its noise, measured while every axle rolls: one leaving the mean or
  // coming back would move it by its slip.
  speed_noise_.update(rolling_mean_speed_mps_, speed_ok && rolling_axles == n_axles && !sliding);
  // WSP flags blink between dump cycles: a slide counts until slide_hold_s after the last one.
  since_slide_s_ = sliding ? 0.0 : since_slide_s_ + dt_;
  for (std::size_t b = 0; b < t.bogie_count(); ++b)
    since_bogie_slide_s_[b] = bogie_sliding[b] ? 0.0 : since_bogie_slide_s_[b] + dt_;
  sliding = since_slide_s_ < k.slide_hold_s;

  out_.emergency = emergency;

  const double commanded = commanded_decel(cmd, speed);
  // Started (or restarted by systemd) while the train brakes on the bogie
  // units' local backup: the jerk limit goes on from the deceleration the
  // cylinders and ED give now, and each braking bogie's rate limit from its
  // cylinder, so that taking the loop back does not first release the brake;
  // its supervision's model starts there too. Only a bogie that says it is on
  // backup: a transducer stuck high at start is not a brake to keep. (Below
  // the return spring's pressure a cylinder gives no force: nothing to keep.)
  if (!started_ && pressures_ok) {
    started_ = true;
    const double spring_pa = spring_pressure_pa(t.brake);
    bool applied = false;
    for (std::size_t b = 0; b < t.bogie_count(); ++b)
      if (in.bogies[b].backup_active && in.bogies[b].cylinder_pressure_pa > spring_pa) {
        out_.target_pressure_pa[b] = std::min(in.bogies[b].cylinder_pressure_pa, t.max_cylinder_pressure_pa);
        bogie_supervision_.start_from(b, in.bogies[b].cylinder_pressure_pa);
        applied = true;
      }
    if (applied && braking && !emergency) target_decel_ = nominal / m.equivalent_total_kg;
  }
  target_ramp_mps3_ = 0;
  if (emergency) {
    target_decel_ = commanded;  // emergency: the nominal emergency force, at once
  } else {
    const double step = t.jerk_limit_mps3 * dt_;
    if (std::abs(commanded - target_decel_) > step)
      target_ramp_mps3_ = std::copysign(t.jerk_limit_mps3, commanded - target_decel_);
    target_decel_ = std::clamp(commanded, target_decel_ - step, target_decel_ + step);
  }
  ep_ahead_mps2_ = k.mode == Mode::adaptive && target_ramp_mps3_ > 0
                       ? std::min(commanded - target_decel_, target_ramp_mps3_ * k.adaptive_ep_lead_s)
                       : 0.0;

  // u of the gain and disturbance estimates (a = k u + d): the adaptive
  // mode's, and in every mode the load's plausibility's (mass_u).
  double ed_expected = 0;
  for (std::size_t c = 0; c < t.car_count; ++c) {
    ed_expected_n_[c] += (out_.ed_request_n[c] - ed_expected_n_[c]) * ed_lag_gain_;
    // A unit that reports a fault is asked for nothing, but ramps out as it
    // does, not as asked: what it still gives is its feedback.
    if (t.cars[c].motor && in.ed[c].valid)
      ed_expected += in.ed[c].fault ? std::max(0.0, finite_or(in.ed[c].achieved_n, 0.0)) : ed_expected_n_[c];
  }
  const auto failed = bogie_supervision_.failed();
  if (braking && (failed & ~estimated_failed_).any()) restart_estimates();
  estimated_failed_ = braking ? failed : std::bitset<kMaxBogies>{};
  // EP as the cylinders' model gives it from what was sent, not as measured:
  // the estimate is made in the units of what is sent, so that a cylinder that
  // delivers less (a leak, the hold band) shows in k rather than hiding in u;
  // but one that is there early, ahead of the model, by what it delivers
  // (BogieSupervision::delivered_pa).
  // A failed bogie gives what the redistribution counts (cut out: what it
  // measures; a transducer stuck high: nothing), and no more than was sent.
  // Nor does a bogie whose WSP has dumped, until it has refilled (dead time
  // and three lags): the model does not know of the dump, and the refill
  // would read as a weak train.
  double ep_expected = 0, ep_read = 0;
  for (std::size_t b = 0; b < t.bogie_count(); ++b) {
    const auto& bogie = in.bogies[b];
    double pressure = bogie_supervision_.delivered_pa(b);
    if (failed[b]) pressure = std::min(pressure, failed_bogie_pressure_pa(bogie, b));
    else if (since_bogie_slide_s_[b] < refill_s_)
      pressure = std::min(pressure, finite_or(bogie.cylinder_pressure_pa, 0.0));
    ep_expected += bogie_force_n(t.brake, bogie_friction(b), pressure);
    const double reading = bogie.pressure_valid ? finite_or(bogie.cylinder_pressure_pa, pressure) : pressure;
    ep_read += bogie_force_n(t.brake, bogie_friction(b), std::min(pressure, reading));
  }
  const double u = (ep_expected + ed_expected) / m.equivalent_total_kg;
  const double ed_u = ed_expected / m.equivalent_total_kg;
  // The load is judged by EP as above, or as the cylinder reads where that
  // is less: the mass is a diagnosis, and a cylinder slower than the model,
  // or leaking, is not a heavier train (by the model, with relay valves 1.5
  // and 1.75 times slower than it, 10 of 80 paper stops in adaptive raised
  // load_implausible on a right load reading). Not more: a transducer stuck
  // high is no lighter train.
  const double mass_u = (ep_read + ed_expected) / m.equivalent_total_kg;

  // The estimator runs whenever the train brakes (beta_hat shows in every mode);
  // the mode decides whether its output is applied.
  const bool usable = speed_ok && pressures_ok && ed_ok;
  const double span_s = dt_ + gap_s_;  // since the last period with every input
  const double beta = disturbance_correction(braking && !emergency, usable, sliding, speed, nominal / m.equivalent_total_kg);
  double correction = 0;  // m/s^2 added to the target deceleration
  Mode mode = k.mode;
  s.degraded = false;
  const bool lost = braking && !emergency && gap_s_ > k.ride_through_s;  // longer than a late frame
  if (k.mode == Mode::decel) {
    s.degraded = lost;
    correction = -beta;
  } else if (k.mode == Mode::pi) {
    s.degraded = !speed_ok && lost;
    // Through a late speed frame the PI correction holds, as beta does.
    if (speed_ok) pi_held_ = pi_correction(braking && !emergency, sliding, target_decel_, reference_.decel_mps2());
    else if (lost || !braking) pi_held_ = 0;
    correction = pi_held_;
  } else if (k.mode == Mode::adaptive) {
    s.degraded = lost;
    // The target the cylinders will meet: where the train will be when what is sent now arrives.
    const double anticipated = emergency ? 0.0
                                         : commanded_decel(cmd, std::max(0.0, speed - target_decel_ * cylinder_lead_s_)) -
                                               commanded_decel(cmd, speed);
    adaptive_target_ = target_decel_ + (sliding ? std::min(0.0, anticipated) : anticipated);  // no more force into a slide
    correction = adaptive_correction(braking && !emergency, usable, sliding, rolling_mean_speed_mps_, u, ed_u, span_s) +
                 adaptive_target_ - target_decel_;
  }
  if (s.degraded) mode = Mode::nominal;

  // In emergency the correction is 0 and target_decel_ the emergency deceleration.
  const double decel = braking ? std::max(0.0, target_decel_ + correction) : 0.0;
  const double force = finite_or(m.equivalent_total_kg * decel, 0.0);
  // The force the loop asks for over what the load reading gives the target
  // with: above 1 the train needs more (heavier, weaker pads, or downhill).
  // The adhesion limits defend that force, gradient and all; the load itself
  // is judged by the mass alone (below).
  const double force_ratio = braking && target_decel_ > 0.3 ? decel / target_decel_ : 1.0;
  since_initiation_s_ = braking ? since_initiation_s_ + dt_ : 0.0;
  // Watched from the build-up; the correction of decel and pi once it has
  // reached the rail after their delay (what they do in it is by design). In
  // emergency no mode corrects: all are judged alike.
  const bool watchable = braking && since_initiation_s_ >= config_.supervision.decel_from_s && speed_ok &&
                         speed >= config_.supervision.min_speed_mps;
  const bool watched = watchable && !sliding;
  sliding_decel_.update(braking, speed_ok && reference_.tracking(), speed, target_decel_, dt_);
  const bool delayed = (k.mode == Mode::decel || k.mode == Mode::pi) && !emergency;
  const bool corrected = since_initiation_s_ >= config_.supervision.decel_from_s + (delayed ? k.delay_s : 0.0);
  // The load is judged by the mass the loop implies, told from a gradient
  // (k from d): a downhill is no heavier train.
  const double mass_ratio = implied_mass_ratio(braking && !emergency, usable, sliding, mass_u, ed_u, span_s);
  supervise(in, braking, emergency, watched, watchable && sliding && sliding_decel_.known(), watched && corrected,
            finite_or(mass_ratio, 1.0));
  hold(in, braking, speed, speed_ok, u - ed_u, m);
  blend(in, braking, force, m, force_ratio, speed, speed_ok);

  s.mode = mode;
  s.brake_active = braking;
  s.emergency = emergency;
  s.beta_hat = beta_hat_;
  // What was applied this period, as the paper's beta would be.
  s.beta_hat_final = (k.mode == Mode::decel || k.mode == Mode::adaptive) ? -correction : 0.0;
  s.target_decel_mps2 = target_decel_;
  s.measured_decel_mps2 = reference_.decel_mps2();
  s.reference_speed_mps = speed;
  s.nominal_mass_kg = m.equivalent_total_kg;
  s.nominal_force_n = nominal;
  s.target_force_n = force;
  return out_;
}

}  // namespace brake::control
