#pragma once
// Brake-performance supervision, in every mode: does the train decelerate as
// commanded, does every bogie follow its target, and does the load reading
// agree with what the closed loop finds. Each a small state machine fed once
// per period; the controller acts on what they find. Pure, no heap.
#include <array>
#include <bitset>

#include "brake/control/train_config.hpp"

namespace brake::control {

// The train decelerating less (shortfall) or more (excess) than its target by
// more than the margin (a fraction of the target, bounded), on average over
// the last `decel_time_s` it was watched: braking, past the build-up, above
// the speed where deceleration can be measured, no axle sliding (through a
// slide the controller watches for a shortfall by SlidingDeceleration). An excess
// only over a window wholly `excess_watched`: decel and pi over-brake by
// design in their delay, but a train short in it is short. Judged on the
// window's mean, not period by period: the measured deceleration of phonic
// wheels scatters by some 0.05 m/s^2, and a train 0.2 short whose every few
// periods read within the margin must not go unreported for a whole stop.
// Clears once the mean has been within the margin for a window's time, and
// on release.
class DecelSupervision {
 public:
  DecelSupervision(const SupervisionConfig& config, double period_s) noexcept;
  void update(bool braking, bool watched, bool excess_watched, double target_mps2, double measured_mps2) noexcept;
  bool shortfall() const noexcept { return shortfall_; }
  bool excess() const noexcept { return excess_; }
  // Measured - target, the mean over the window as last judged (over what of it there is).
  double error_mps2() const noexcept { return error_; }

 private:
  // The window in blocks of watched periods: it moves on a twentieth of its
  // time at a time (a window of fewer periods, one period at a time).
  static constexpr std::size_t kMaxBlocks = 20;
  SupervisionConfig c_;
  std::size_t window_blocks_ = kMaxBlocks, block_periods_ = 1;
  std::array<double, kMaxBlocks> block_sum_{};         // summed error of the last finished blocks
  std::array<double, kMaxBlocks> block_target_sum_{};  // ... and their summed target
  std::size_t blocks_ = 0, head_ = 0;        // finished blocks in the window, the oldest's slot
  double open_sum_ = 0, open_target_sum_ = 0;  // the block being filled
  std::size_t open_periods_ = 0;
  std::size_t within_blocks_ = 0;            // judged within the margin in a row
  std::size_t excess_periods_ = 0;           // watched for an excess in a row
  bool shortfall_ = false, excess_ = false;
  double error_ = 0;
};

// The train's deceleration while an axle slides, for the shortfall: the
// reference speed's fall over some seconds, between instants when it was a
// rolling axle's. In a slide the reference is carried on at its limits or
// catches up after one, and its derivative says nothing; between WSP dumps
// the axles roll again, and the reference is then the train's speed less the
// axle's creep. An instant counts once the reference has tracked for
// kSteadyS and fallen meanwhile as a train can: not rising (after a slide of
// every axle it meets a wheel spinning up, 5 m/s below the train on one car
// at 0.11), nor faster than the target by kCreepingMps2 (an axle creeping
// into its next slide, 0.5 m/s behind the train before it is flagged). A
// braked axle is never faster than the train, so of each half second the
// instant kept is the one highest above a line falling at the target (the
// least creep); the fall is taken from the highest of the last 1.5 s to the
// highest at least half of kSpanS before it. Within some 0.1 m/s of the train
// at either end: kResolutionMps2. Rail that slides all through a stop would
// otherwise leave a train braking at a third of its target unreported.
class SlidingDeceleration {
 public:
  static constexpr double kSpanS = 4.0;
  static constexpr double kSteadyS = 0.15;
  static constexpr double kCreepingMps2 = 0.3;
  static constexpr double kResolutionMps2 = 0.05;
  void update(bool braking, bool tracking, double speed_mps, double target_mps2, double dt_s) noexcept;
  bool known() const noexcept { return known_; }
  double decel_mps2() const noexcept { return decel_mps2_; }  // 0 while not known

 private:
  struct Instant {
    double time_s = 0, speed_mps = 0;
    bool tracked = false;
  };
  // The span in slots of half a second and the one being filled, each with
  // its instant highest above the line.
  static constexpr std::size_t kSlots = 9;
  static constexpr double kSlotS = kSpanS / (kSlots - 1);
  // The reference over the last kSteadyS it tracked, an eighth of it apart.
  static constexpr std::size_t kRecent = 9;
  // Of the instants kept from `from_s` to `to_s`, the highest above the line.
  const Instant* highest(double from_s, double to_s, double target_mps2) const noexcept;
  std::array<Instant, kSlots> slots_{};
  std::size_t now_ = 0;  // the slot being filled
  double time_s_ = 0, slot_end_s_ = kSlotS;
  std::array<Instant, kRecent> recent_{};
  std::size_t recent_newest_ = 0, recent_count_ = 0;
  bool known_ = false;
  double decel_mps2_ = 0;
};

// A bogie whose measured pressure stays further than the band from what its
// target should have given by now (the target through the cylinder's dead
// time and lag) for longer than the time, outside WSP activity, or that
// reports its local backup for that time, is failed until the next release. Far beyond
// the band the time shortens in proportion: n bands off, a (n - 1)th of it.
// While it closes on the model (by 5 kPa in 0.1 s), or behind it rises
// towards its target as fast as a valve kSlowestLag times slower than the
// model would (in emergency, by 5 kPa in 0.1 s: the pilot's pace near the
// reservoir), the time stands still: a slow fill that arrives is no fault, a
// cut-out or a leak does not close, and stops short; nor does a reading
// beyond its target, that the model only moves towards.
// A reading back after longer than the dead time restarts the model from it.
// A WSP dump empties the cylinder: a bogie whose reading does not fall in two
// of its dumps reads something other than its cylinder (a transducer stuck),
// and is failed too. The slide flags are taken to mean that the unit dumps.
class BogieSupervision {
 public:
  BogieSupervision(const SupervisionConfig& config, double period_s) noexcept;
  // targets_pa: what the gateway commanded last period; measured_pa and the
  // rest: this period's feedback of each bogie. dumping: its WSP flags a
  // slide now (and dumps); wsp_active: that, or it has not refilled since.
  // emergency: the targets are an emergency's step.
  void update(bool braking, bool emergency, std::size_t bogies, const std::array<double, kMaxBogies>& targets_pa,
              const std::array<double, kMaxBogies>& measured_pa, const std::bitset<kMaxBogies>& measured,
              const std::bitset<kMaxBogies>& dumping, const std::bitset<kMaxBogies>& wsp_active,
              const std::bitset<kMaxBogies>& backup) noexcept;
  // The model of a bogie from a cylinder at this pressure, as if it had held it for ever.
  void start_from(std::size_t bogie, double pressure_pa) noexcept;
  const std::bitset<kMaxBogies>& failed() const noexcept { return failed_; }
  double expected_pa(std::size_t bogie) const noexcept { return expected_[bogie]; }
  // What the bogie gives, for the estimates: the model's pressure, or its
  // reading while that leads the model on the way to the target (seen
  // moving there, by more than kLeadPa beyond what it read off the model
  // when both last stood still), no further than the target, until the
  // model has all but arrived. A cylinder faster than the model has given
  // that force; one behind it has not, whatever the reason.
  double delivered_pa(std::size_t bogie) const noexcept { return delivered_[bogie]; }

 private:
  static constexpr std::size_t kDelaySlots = 128;  // dead times up to 1.28 s at 10 ms
  SupervisionConfig c_;
  double dt_;
  std::size_t dead_periods_;
  double lag_gain_;
  // The share of its distance to the target that the slowest valve still working fills in 0.1 s (kSlowestLag).
  double slowest_share_;
  std::array<std::array<double, kDelaySlots>, kMaxBogies> history_{};
  std::size_t head_ = 0;
  std::array<double, kMaxBogies> expected_{}, delivered_{}, settled_off_pa_{}, off_s_{};
  std::array<double, kMaxBogies> unread_s_{};  // how long without a reading
  // Closing: the distance to the model this many periods ago was larger by
  // this, or the reading, behind the model, was as far short of where it is.
  static constexpr std::size_t kConvergeSlots = 10;
  static constexpr double kClosingPa = 5e3;
  static constexpr double kLeadPa = 10e3;  // a lead on the model beyond the bogie units' hold band
  // The slowest relay valve still working, in lags of the model: filling, the
  // reading rises at least as fast as a cylinder that much slower would.
  static constexpr double kSlowestLag = 3;
  std::array<std::array<double, kConvergeSlots>, kMaxBogies> past_off_{}, past_measured_{};
  std::size_t converge_head_ = 0;
  // A dump judged after this long: by then a cylinder at 30 kPa or more has
  // lost a third (the bench's dump, 0.25 s; its dumps last 0.12-0.22 s).
  static constexpr double kDumpJudgedS = 0.1;
  static constexpr double kDumpFromPa = 30e3;
  static constexpr double kDumpFallPa = 6e3;  // four times the bench transducer's noise
  static constexpr int kDumpsUnanswered = 2;
  std::array<double, kMaxBogies> dump_s_{}, dump_from_pa_{};
  std::array<bool, kMaxBogies> dump_fell_{};
  std::array<int, kMaxBogies> dumps_unanswered_{};
  std::bitset<kMaxBogies> failed_, leading_;
};

// The load reading against the mass the closed loop brakes as: when the train
// needs more than the margin more force than its reading says, for longer
// than the time, the reading is implausible (low). Latched until standstill.
// The loop cannot tell a heavier train from weaker pads: either raises it.
class LoadPlausibility {
 public:
  LoadPlausibility(const SupervisionConfig& config, double period_s) noexcept : c_(config), dt_(period_s) {}
  // implied_over_reading: the mass the loop implies over the reading's (1 when they agree).
  void update(bool watched, bool standstill, double implied_over_reading) noexcept;
  bool implausible() const noexcept { return implausible_; }
  double worst_ratio() const noexcept { return worst_; }

 private:
  SupervisionConfig c_;
  double dt_;
  double beyond_s_ = 0;
  bool implausible_ = false;
  double worst_ = 1;
};

}  // namespace brake::control
