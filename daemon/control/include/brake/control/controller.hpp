#pragma once
// The train-level braking-force management of the master EBCU: one step per
// control period, from an input snapshot to target pressures and ED requests.
// Pure: no I/O, no clock, no heap after construction, deterministic.
#include <array>
#include <bitset>
#include <cstdint>
#include <limits>

#include "brake/control/beta_estimator.hpp"
#include "brake/control/gain_disturbance_estimator.hpp"
#include "brake/control/holding_brake.hpp"
#include "brake/control/reference_speed.hpp"
#include "brake/control/speed_noise.hpp"
#include "brake/control/supervision.hpp"
#include "brake/control/train_config.hpp"
#include "brake/control/wheel_calibration.hpp"

namespace brake::control {

enum class Demand : std::uint8_t { release, service, fast, emergency, ato };

struct CommandInput {
  Demand demand = Demand::release;
  double service_level = 0;  // 0..1 of full service
  double ato_target_mps2 = 0;
  bool emergency_traction = false;
  bool traction_request = false;  // the driver asks for traction: the holding brake may release
  bool valid = false;        // false: stale or never received -> full-service braking
};

struct BogieInput {
  std::array<double, kAxlesPerBogie> axle_speed_mps{};
  std::array<bool, kAxlesPerBogie> sliding{};
  double cylinder_pressure_pa = 0;
  double load_pressure_pa = 0;
  bool backup_active = false;  // the bogie unit brakes on its own: it has lost our targets
  bool speed_valid = false;
  bool pressure_valid = false;
  bool load_valid = false;
};

struct EdInput {
  double achieved_n = 0;
  double available_n = 0;
  bool fault = false;
  bool valid = false;
  double tractive_n = 0;  // tractive effort applied
};

struct Inputs {
  CommandInput command;
  std::array<BogieInput, kMaxBogies> bogies{};
  std::array<EdInput, kMaxCars> ed{};
};

struct Faults {
  bool command_stale = false;
  bool speed_stale = false;
  bool pressure_stale = false;
  bool load_stale = false;
  bool ed_stale = false;
  bool output_limited = false;  // a pressure hit p_max or the adhesion limit, or a non-finite value was replaced
  // Supervision (supervision.hpp):
  bool decel_shortfall = false;  // the train brakes less than commanded: the TCMS must know
  bool decel_excess = false;
  bool load_implausible = false; // the loop needs much more force than the load reading says
  bool bogie_fault = false;      // a bogie does not follow its target (failed_bogies says which)
};

struct Status {
  Mode mode = Mode::nominal;  // effective mode this period
  bool degraded = false;      // configured mode not available this period
  bool brake_active = false;
  bool emergency = false;
  double beta_hat = 0;
  double beta_hat_final = 0;
  double target_decel_mps2 = 0;    // after the jerk limit
  double measured_decel_mps2 = 0;
  double reference_speed_mps = 0;
  double nominal_mass_kg = 0;      // including rotating mass
  double nominal_force_n = 0;      // F_B_nom from feedback, Eq. (3)
  double target_force_n = 0;
  double decel_error_mps2 = 0;      // measured - target, as supervision last judged it (its window's mean)
  double load_ratio = 1;            // the mass the loop brakes as over the load reading's
  double defended_mass_kg = 0;      // the static mass the adhesion limits are drawn for
  std::uint16_t failed_bogies = 0;  // bit b: bogie b failed until the next release
  bool holding_brake = false;       // held at standstill (holding_brake.hpp)
  bool rollback = false;            // moved while held: full-service braking until traction is requested
  Faults faults;
};

struct Outputs {
  std::array<double, kMaxBogies> target_pressure_pa{};
  std::array<double, kMaxCars> ed_request_n{};
  bool emergency = false;
  Status status;
};

class Controller {
 public:
  explicit Controller(const Config& config);  // throws std::invalid_argument on an invalid config
  const Outputs& step(const Inputs& in) noexcept;
  // Hot standby, at takeover: continue from the master's last applied
  // correction (GatewayStatus.beta_hat_final, decel mode).
  void adopt_correction(double beta_hat_final_mps2) noexcept;
  // Hot standby, every period: the target the bogie follows is the master's,
  // so the rate limit moves from it and the bogie supervision judges by it.
  void follow(std::size_t bogie, double target_pressure_pa) noexcept;
  const Config& config() const noexcept { return config_; }
  const Outputs& outputs() const noexcept { return out_; }
  // Every cylinder has been read once: a restart mid-brake has taken over from the bogie units' backup.
  bool started() const noexcept { return started_; }

 private:
  struct Masses {
    std::array<double, kMaxBogies> static_kg{};
    std::array<double, kMaxBogies> aw3_kg{};  // at crush load: the most a bogie can carry
    double static_total_kg = 0;
    double equivalent_total_kg = 0;
  };
  Masses masses(const Inputs& in, Faults& faults) const noexcept;
  double commanded_decel(const CommandInput& cmd, double speed) const noexcept;
  // watched: the deceleration is judged, no axle sliding; slide_watched: it is
  // judged through a slide (SlidingDeceleration); corrected_watched: watched,
  // and a correction the mode makes (decel and pi after their delay) has reached the rail.
  void supervise(const Inputs& in, bool braking, bool emergency, bool watched, bool slide_watched,
                 bool corrected_watched, double mass_ratio) noexcept;
  // friction_decel: what the friction brake applied gives the train (u without ED).
  void hold(const Inputs& in, bool braking, double speed, bool speed_ok, double friction_decel,
            const Masses& m) noexcept;
  // F_B_nom from the feedback; ed_n is its ED part.
  double nominal_force(const Inputs& in, bool& pressures_ok, bool& ed_ok, double& ed_n) const noexcept;
  double disturbance_correction(bool braking, bool usable, bool sliding, double speed,
                                double nominal_decel) noexcept;
  double pi_correction(bool braking, bool sliding, double target, double measured) noexcept;
  void restart_estimates() noexcept;
  double adaptive_correction(bool braking, bool usable, bool sliding, double speed, double nominal_decel,
                             double ed_decel, double span_s) noexcept;
  // The mass the loop implies over the reading's, in the modes other than
  // adaptive (which has its estimate): 1/k of the gain and disturbance estimate.
  double implied_mass_ratio(bool braking, bool usable, bool sliding, double nominal_decel, double ed_decel,
                            double span_s) noexcept;
  void blend(const Inputs& in, bool braking, double target_force, const Masses& m, double defended_factor,
             double speed, bool speed_ok) noexcept;
  double bogie_friction(std::size_t bogie) const noexcept;
  double failed_bogie_pressure_pa(const BogieInput& bogie, std::size_t b) const noexcept;

  Config config_;
  double dt_;
  BetaEstimator estimator_;
  ReferenceSpeed reference_;
  WheelCalibration wheels_;
  DecelSupervision decel_supervision_;
  SlidingDeceleration sliding_decel_;
  BogieSupervision bogie_supervision_;
  LoadPlausibility load_plausibility_;
  HoldingBrake holding_;
  double holding_beta_ = 0;  // beta_hat last seen while moving: the gradient the holding brake holds against
  std::array<double, kMaxBogies> hold_floor_pa_{};  // no target below this while held
  std::array<double, kMaxBogies> pmax_force_n_{};  // what each bogie gives at p_max, by the preset
  // The noise of the rolling axles' mean speed, for the adaptive mode's
  // estimator: over a second, long enough to measure it by the time the
  // cylinders' force arrives, short enough to follow it as it changes with
  // speed (45-tooth wheels: 0.033 m/s a sample at 140 km/h, 0.039 30 s
  // into the stop).
  static constexpr double kSpeedNoiseMemoryS = 1.0;
  SpeedNoise speed_noise_;
  double cylinder_lead_s_;   // how long what is sent takes to act: the cylinders' dead time and lag
  double refill_s_;          // from a bogie's last slide until its cylinders have refilled after the dump
  double ed_lag_gain_;       // a traction unit's response per period (adaptive_ed_lag_s)
  // The hand-over's growth is taken over this much of the speed to come:
  // short against the cylinders' lag, long against the period.
  static constexpr double kPlanStepS = 0.1;
  double since_initiation_s_ = 0;
  bool estimating_ = false;
  double braking_time_s_ = 0;
  double gap_s_ = 0;         // how long the feedback has been unusable while braking
  double applied_beta_ = 0;  // beta_hat_final after beta_rate_mps3
  double beta_hat_ = 0;
  double since_slide_s_ = 1e9;  // since an axle of the train last slid
  std::array<double, kMaxBogies> since_bogie_slide_s_{};  // since an axle of this bogie did
  struct UnconfirmedSlip {
    double below_s = 0;     // below the reference this long without a break
    double slipping_s = 0;  // below the reference with no WSP flag, summed ...
    double clear_s = 0;     // ... until it has been clear for slide_hold_s
  };
  static constexpr double kSlipQualifyS = 0.03;  // below for less is a reading's dip, not a slide
  std::array<UnconfirmedSlip, kMaxBogies * kAxlesPerBogie> unconfirmed_slips_{};
  double rolling_mean_speed_mps_ = 0;
  double beta_final_ = 0;
  double pi_integral_ = 0;
  double pi_held_ = 0;       // the PI correction of the last period with a speed
  GainDisturbanceEstimator adaptive_;
  bool adaptive_running_ = false, adaptive_on_ = false;
  bool adaptive_relearning_ = false;  // restarted mid-brake: the correction holds until the new estimate is certain
  double adaptive_restart_d_mps2_ = 0;  // ... which starts from the disturbance the old one had
  double adaptive_time_s_ = 0, adaptive_final_ = 0, adaptive_applied_ = 0;
  GainDisturbance adaptive_held_;    // the estimate the correction is made from (dead zone)
  double adaptive_drift_s_ = 0;      // how long the estimate has been off it by the inner band
  double adaptive_since_less_s_ = std::numeric_limits<double>::infinity();  // since it last moved to less force
  double adaptive_trim_ = 0;         // m/s^2: the integrated part of the correction
  bool adaptive_slid_ = false;       // an axle slid in this brake application
  double adaptive_slide_cap_ = 1e9;  // the correction when it first did, risen since
  bool adaptive_sliding_ = false;    // in the last period
  double adaptive_recovery_mps3_ = 0;  // how fast the cap rises now
  double adaptive_slide_floor_ = -1e9;  // the correction from before the first slide's creep
  // The estimate and the correction a while back, oldest first: a slide is
  // flagged only once an axle has crept away, and the creep read as a train
  // braking too hard.
  struct AdaptivePast {
    GainDisturbanceEstimator estimator;
    double correction_mps2;
  };
  std::array<AdaptivePast, 4> adaptive_past_;
  double adaptive_past_due_s_ = 0;  // when the next is taken
  // The failed bogies the estimates' u was made with: a bogie failed since
  // was in u at its model's pressure, and what they learnt of k is partly its.
  std::bitset<kMaxBogies> estimated_failed_;
  // In the other modes the same estimate, run beside the control for the
  // load's plausibility only: the paper's beta lumps a gradient with the mass.
  GainDisturbanceEstimator mass_estimator_;
  bool mass_estimating_ = false;
  double mass_restart_d_mps2_ = 0;  // the disturbance it starts from (restart_estimates)
  double mass_ratio_ = 1;
  // What the traction units were asked for, through their response: the
  // adaptive mode's ED force, so that an error of their feedback is not one of its.
  std::array<double, kMaxCars> ed_expected_n_{};
  // What each traction unit reports it can give; in the adaptive mode through its response.
  std::array<double, kMaxCars> ed_available_n_{};
  double adaptive_target_ = 0;  // the target ahead by the cylinders' dead time and lag
  double target_decel_ = 0;
  std::array<double, kMaxBogies> fallback_pressure_pa_{};
  double ed_planned_n_ = 0;  // what ED was asked for last period, without the adaptive mode's lead
  double target_ramp_mps3_ = 0;  // the jerk limit's slope while it limits the target, else 0
  bool started_ = false;         // the first period with every cylinder's reading is behind
  double ep_ahead_mps2_ = 0;     // where that ramp will be a cylinder dead time from now (adaptive mode)
  Outputs out_;
};

}  // namespace brake::control
