#include "brake/control/supervision.hpp"

#include <algorithm>
#include <cmath>

namespace brake::control {

DecelSupervision::DecelSupervision(const SupervisionConfig& config, double period_s) noexcept : c_(config) {
  const auto periods = static_cast<std::size_t>(std::max(1L, std::lround(config.decel_time_s / period_s)));
  window_blocks_ = std::min(kMaxBlocks, periods);
  block_periods_ = static_cast<std::size_t>(
      std::max(1L, std::lround(static_cast<double>(periods) / static_cast<double>(window_blocks_))));
}

void DecelSupervision::update(bool braking, bool watched, bool excess_watched, double target_mps2,
                              double measured_mps2) noexcept {
  if (!braking) {
    blocks_ = head_ = open_periods_ = within_blocks_ = excess_periods_ = 0;
    open_sum_ = open_target_sum_ = error_ = 0;
    shortfall_ = excess_ = false;
    return;
  }
  if (!watched) return;  // hold what was found: a slide not measured, or the last metres, say nothing new
  excess_periods_ = excess_watched ? excess_periods_ + 1 : 0;
  open_sum_ += measured_mps2 - target_mps2;
  open_target_sum_ += target_mps2;
  if (++open_periods_ < block_periods_) return;
  // A block is complete: it takes the oldest's place, and the window is judged.
  block_sum_[head_] = open_sum_;
  block_target_sum_[head_] = open_target_sum_;
  head_ = (head_ + 1) % window_blocks_;
  blocks_ = std::min(blocks_ + 1, window_blocks_);
  open_sum_ = open_target_sum_ = 0;
  open_periods_ = 0;
  double sum = 0, target_sum = 0;
  for (std::size_t i = 0; i < blocks_; ++i) {
    sum += block_sum_[i];
    target_sum += block_target_sum_[i];
  }
  const auto periods = static_cast<double>(blocks_ * block_periods_);
  error_ = sum / periods;
  const double margin = c_.decel_margin_at(target_sum / periods);
  if (blocks_ < window_blocks_) return;  // not yet a whole window watched
  if (error_ < -margin) shortfall_ = true;
  if (error_ > margin && excess_periods_ >= blocks_ * block_periods_) excess_ = true;
  within_blocks_ = std::abs(error_) <= margin ? within_blocks_ + 1 : 0;
  if (within_blocks_ >= window_blocks_) shortfall_ = excess_ = false;
}

namespace {
double above_line(double time_s, double speed_mps, double target_mps2) { return speed_mps + target_mps2 * time_s; }
}  // namespace

void SlidingDeceleration::update(bool braking, bool tracking, double speed_mps, double target_mps2,
                                 double dt_s) noexcept {
  if (!braking) {
    *this = {};
    return;
  }
  time_s_ += dt_s;
  if (time_s_ >= slot_end_s_) {
    now_ = (now_ + 1) % kSlots;
    slots_[now_] = {};
    slot_end_s_ += kSlotS;
  }
  if (!tracking) recent_count_ = 0;
  constexpr double kRecentEveryS = kSteadyS / (kRecent - 1);
  if (tracking && (recent_count_ == 0 || time_s_ - recent_[recent_newest_].time_s >= kRecentEveryS * (1 - 1e-9))) {
    recent_newest_ = (recent_newest_ + 1) % kRecent;
    recent_[recent_newest_] = {time_s_, speed_mps, true};
    recent_count_ = std::min(recent_count_ + 1, kRecent);
  }
  if (recent_count_ == kRecent) {  // tracked for kSteadyS
    const Instant& then = recent_[(recent_newest_ + 1) % kRecent];
    const double fall_mps2 = (then.speed_mps - speed_mps) / (time_s_ - then.time_s);
    auto& kept = slots_[now_];
    if (fall_mps2 >= 0 && fall_mps2 <= target_mps2 + kCreepingMps2 &&
        (!kept.tracked || above_line(time_s_, speed_mps, target_mps2) >
                              above_line(kept.time_s, kept.speed_mps, target_mps2)))
      kept = {time_s_, speed_mps, true};
  }
  // The newer end: the last 1.5 s, the slot being filled and the two before it.
  const Instant* newer = highest(slot_end_s_ - 3 * kSlotS, time_s_, target_mps2);
  const Instant* older = newer ? highest(-1, newer->time_s - 0.5 * kSpanS, target_mps2) : nullptr;
  known_ = older != nullptr;
  decel_mps2_ = known_ ? (older->speed_mps - newer->speed_mps) / (newer->time_s - older->time_s) : 0.0;
}

const SlidingDeceleration::Instant* SlidingDeceleration::highest(double from_s, double to_s,
                                                                 double target_mps2) const noexcept {
  const Instant* best = nullptr;
  double best_above = 0;
  for (const auto& i : slots_) {
    if (!i.tracked || i.time_s < from_s || i.time_s > to_s) continue;
    const double above = above_line(i.time_s, i.speed_mps, target_mps2);
    if (!best || above > best_above) {
      best = &i;
      best_above = above;
    }
  }
  return best;
}

BogieSupervision::BogieSupervision(const SupervisionConfig& config, double period_s) noexcept
    : c_(config),
      dt_(period_s),
      dead_periods_(std::min(kDelaySlots - 1, static_cast<std::size_t>(std::lround(config.cylinder_dead_time_s / period_s)))),
      lag_gain_(1 - std::exp(-period_s / config.cylinder_tau_s)),
      slowest_share_(static_cast<double>(kConvergeSlots) * period_s /
                     (config.cylinder_dead_time_s + kSlowestLag * config.cylinder_tau_s)) {}

void BogieSupervision::start_from(std::size_t bogie, double pressure_pa) noexcept {
  if (bogie >= kMaxBogies) return;
  history_[bogie].fill(pressure_pa);
  expected_[bogie] = pressure_pa;
  off_s_[bogie] = 0;
}

void BogieSupervision::update(bool braking, bool emergency, std::size_t bogies, const std::array<double, kMaxBogies>& targets_pa,
                              const std::array<double, kMaxBogies>& measured_pa, const std::bitset<kMaxBogies>& measured,
                              const std::bitset<kMaxBogies>& dumping, const std::bitset<kMaxBogies>& wsp_active,
                              const std::bitset<kMaxBogies>& backup) noexcept {
  const std::size_t delayed = (head_ + kDelaySlots - dead_periods_) % kDelaySlots;
  for (std::size_t b = 0; b < bogies && b < kMaxBogies; ++b) {
    // A reading back after longer than the dead time (this unit's bus was
    // down): what the bogie was sent meanwhile is not known here, so its
    // model starts again from where the cylinder is.
    if (measured[b] && unread_s_[b] >= c_.cylinder_dead_time_s) start_from(b, measured_pa[b]);
    unread_s_[b] = measured[b] ? 0 : unread_s_[b] + dt_;
    history_[b][head_] = targets_pa[b];
    // The model of a bogie that works: the target a dead time ago, through the cylinder's lag.
    expected_[b] += (history_[b][delayed] - expected_[b]) * lag_gain_;
    delivered_[b] = expected_[b];
    const bool was_leading = leading_[b];
    leading_[b] = false;
    // Where the reading was 0.1 s ago, released or braking: a transducer
    // stuck before the brake has not moved when it begins.
    const double past_measured = past_measured_[b][converge_head_];
    if (measured[b]) past_measured_[b][converge_head_] = measured_pa[b];
    // Where the model has arrived, what the reading is off it: the
    // transducer's offset and the hold band, not a lead of the cylinder.
    const double asked = targets_pa[b] - expected_[b];
    if (measured[b] && !wsp_active[b] && std::abs(asked) <= kLeadPa)
      settled_off_pa_[b] = measured_pa[b] - expected_[b];
    if (!dumping[b]) dump_s_[b] = 0;
    if (!braking) {
      failed_[b] = false;
      off_s_[b] = 0;
      dumps_unanswered_[b] = 0;
      continue;
    }
    // A dump that does not show in the reading: below a transducer stuck low
    // its unit fills the cylinder to the reservoir, and the bogie slides dump
    // after dump at a target within the band of what it reads.
    if (dumping[b] && measured[b]) {
      if (dump_s_[b] == 0) {
        dump_from_pa_[b] = measured_pa[b];
        dump_fell_[b] = false;
      }
      const bool judged = dump_s_[b] >= kDumpJudgedS;
      dump_s_[b] += dt_;
      dump_fell_[b] = dump_fell_[b] || measured_pa[b] < dump_from_pa_[b] - kDumpFallPa;
      if (!judged && dump_s_[b] >= kDumpJudgedS && !dump_fell_[b] && dump_from_pa_[b] >= kDumpFromPa &&
          ++dumps_unanswered_[b] >= kDumpsUnanswered)
        failed_[b] = true;
    }
    // On its local backup for the time, as long as a bogie off its target: a
    // target or two late (a loaded host) is a backup period, not a failed bogie.
    if (backup[b]) {
      off_s_[b] += dt_;
      if (off_s_[b] >= c_.bogie_time_s) failed_[b] = true;
      continue;
    }
    // A WSP dump is meant to miss the target. Without a reading there is
    // nothing to judge, but a reading that drops out now and then does not
    // clear the time either.
    if (wsp_active[b]) off_s_[b] = 0;
    if (wsp_active[b] || !measured[b]) continue;
    // Beyond the band for the time fails it; a bogie many bands off (cut out,
    // a burst hose) sooner, in proportion: at twice the band the time, at seven a sixth of it.
    const double ahead = measured_pa[b] - expected_[b], off = std::abs(ahead);
    // A bogie that closes on its model is following, only slower than it:
    // on a step a pilot that fills towards the reservoir takes longer than
    // the model's lag, and a slow cylinder more so; a fast one is ahead of
    // it, on its way to the target. A reading further than
    // the target by the band, on the model's way, is none of these: a
    // transducer stuck at 230 kPa read within the band of the model rising
    // to 250 kPa 1.2 s into a stop, before the time was up, and its bogie
    // filled to the reservoir and slid unreported.
    // Behind the model, a reading that rises towards its target fast enough
    // is following too, however far it trails. In an emergency, by
    // kClosingPa in 0.1 s: near the reservoir the pilot fills slower than the
    // model's lag (judged without it, a train whose emergency needs
    // 550-600 kPa has a bogie failed in most). Out of one, as fast as the
    // slowest relay valve still working would from there (its distance to
    // the target over the dead time and kSlowestLag lags): a valve up to that
    // much slower than the model trails a step or a ramp all the way (at
    // 1.75 x, 19 of 40 eight-car stops in adaptive had a bogie failed that
    // was only slow); one slower still, or a cylinder that stops short, is
    // failed.
    auto& past = past_off_[b][converge_head_];
    const bool beyond_target = ahead * asked > 0 && off > std::abs(asked) + c_.bogie_band_pa;
    const double still = targets_pa[b] - measured_pa[b];
    const bool behind = -ahead * still > 0 && off <= std::abs(still);
    // The reading rose (or fell) by by_pa, at least kClosingPa, within 0.1 s, the way of `direction`.
    const auto moved_towards = [&](double direction, double by_pa = kClosingPa) {
      return (measured_pa[b] - past_measured) * std::copysign(1.0, direction) >= std::max(kClosingPa, by_pa);
    };
    const bool filling = behind && moved_towards(still, emergency ? 0.0 : std::abs(still) * slowest_share_);
    const bool closing = (off < past - kClosingPa && !beyond_target) || filling;
    // A cylinder there before its model (delivered_pa): leading on the way
    // to the target, once seen moving there, until the model has all but arrived.
    const bool moving = moved_towards(asked);
    const double lead = ahead - settled_off_pa_[b];
    leading_[b] = lead * asked > 0 && std::abs(lead) > kLeadPa && std::abs(asked) > kLeadPa && (was_leading || moving);
    if (leading_[b])
      delivered_[b] = std::clamp(expected_[b] + lead, std::min(expected_[b], targets_pa[b]),
                                 std::max(expected_[b], targets_pa[b]));
    past = off;
    if (off <= c_.bogie_band_pa)
      off_s_[b] = 0;
    else if (!closing)
      off_s_[b] += dt_ * std::max(1.0, off / c_.bogie_band_pa - 1);
    if (off_s_[b] >= c_.bogie_time_s) failed_[b] = true;
  }
  head_ = (head_ + 1) % kDelaySlots;
  converge_head_ = (converge_head_ + 1) % kConvergeSlots;
}

void LoadPlausibility::update(bool watched, bool standstill, double implied_over_reading) noexcept {
  if (standstill) {
    beyond_s_ = 0;
    implausible_ = false;
    worst_ = 1;
    return;
  }
  if (!watched || !std::isfinite(implied_over_reading)) return;
  beyond_s_ = implied_over_reading > 1 + c_.load_margin ? beyond_s_ + dt_ : 0;
  if (beyond_s_ >= c_.load_time_s) implausible_ = true;
  worst_ = std::max(worst_, implied_over_reading);
}

}  // namespace brake::control
