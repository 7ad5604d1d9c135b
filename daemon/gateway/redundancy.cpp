#include "brake/gateway/redundancy.hpp"

#include <algorithm>

namespace brake::gateway {

const char* to_string(Role role) noexcept {
  switch (role) {
    case Role::single: return "single";
    case Role::listening: return "listening";
    case Role::standby: return "standby";
    case Role::master: return "master";
  }
  return "?";
}

Redundancy::Redundancy(const RedundancyConfig& config, double period_s) noexcept
    : config_(config),
      period_s_(period_s),
      window_s_(period_s * config.takeover_periods),
      role_(config.enabled ? Role::listening : Role::single) {}

void Redundancy::foreign(double now_s) noexcept {
  foreign_s_ = now_s;
  ++foreign_count_;
}

void Redundancy::train_heard() noexcept {
  after_master_.heard = true;
  if (partner_unready_since_s_ != kNever) while_master_unready_.heard = true;
}

void Redundancy::car_target_seen(double now_s) noexcept {
  car_target_s_ = now_s;
  after_master_.reset();
  if (!config_.enabled) return foreign(now_s);
  // The partner's claim may follow its first targets by a period (arbitration
  // puts 0x400 before its supervision); judged in step().
  if (!partner_claims_master(now_s) && unclaimed_target_s_ == kNever) unclaimed_target_s_ = now_s;
}

void Redundancy::supervision_seen(std::uint8_t node, Role role, std::uint8_t priority, bool ready,
                                  double now_s) noexcept {
  if (!config_.enabled || node == config_.node || node >= proto::kMaxGatewayNodes || role == Role::single) return foreign(now_s);
  if (now_s - partner_s_ > window_s_) partner_back_s_ = now_s;
  partner_s_ = now_s;
  partner_role_ = role;
  partner_priority_ = priority;
  partner_ready_ = ready;
  if (ready) {
    partner_unready_since_s_ = kNever;
    while_master_unready_.reset();
  } else if (partner_unready_since_s_ == kNever) {
    partner_unready_since_s_ = now_s;
  }
  if (role == Role::master) {
    partner_master_s_ = now_s;
    after_master_.reset();
    master_seen_ = true;
    unclaimed_target_s_ = kNever;
  }
}

void Redundancy::partner_offline() noexcept {
  partner_s_ = partner_master_s_ = car_target_s_ = unclaimed_target_s_ = partner_unready_since_s_ = kNever;
  // Its goodbye was heard: this unit's bus works, there is nothing to doubt.
  after_master_.periods = config_.takeover_periods;
}

// Priorities are distinct by configuration; should they not be, the lower node wins.
bool Redundancy::partner_outranks() const noexcept {
  return partner_priority_ > config_.priority || (partner_priority_ == config_.priority && config_.node != 0);
}

Role Redundancy::step(double now_s, bool ready) noexcept {
  took_over_ = false;
  if (!started_) {
    started_ = true;
    listen_until_s_ = now_s + config_.listen_s;
    last_step_s_ = now_s;
  }
  const bool was_absent = now_s - last_step_s_ > window_s_;
  last_step_s_ = now_s;
  after_master_.period_ended();
  while_master_unready_.period_ended();
  if (unclaimed_target_s_ != kNever && now_s - unclaimed_target_s_ > 2 * period_s_) {
    foreign(now_s);
    unclaimed_target_s_ = kNever;
  }
  foreign_active_ = now_s - foreign_s_ <= kForeignLatchS;
  if (!config_.enabled) return role_;
  if (ready) {
    if (ready_since_s_ == kNever) ready_since_s_ = now_s;
    unready_since_s_ = kNever;
  } else {
    if (unready_since_s_ == kNever) unready_since_s_ = now_s;
    ready_since_s_ = kNever;
  }

  switch (role_) {
    case Role::single: break;
    case Role::listening:
      if (master_heard(now_s)) role_ = Role::standby;
      else if (now_s >= listen_until_s_)
        role_ = (partner_heard(now_s) && partner_outranks()) || !ready ? Role::standby : Role::master;
      break;
    case Role::standby: {
      // Ready again after its own inputs or bus were gone (a bus down and
      // up), it first listens for a takeover time: a live master is heard
      // within it, a silence from before is not a master's failure.
      const bool settled = ready && lasted(ready_since_s_, now_s);
      // A master that falls silent leaves the train talking; a unit that
      // lost its own bus hears neither, though its inputs still look fresh
      // for a takeover time.
      const bool master_silent = !master_heard(now_s) && after_master_.periods >= config_.takeover_periods;
      // A master that still sends but says it lost its own inputs hands
      // over, once this unit has heard the train for twice as long meanwhile:
      // a stall of the train itself makes both units lose their inputs, the
      // master only a period earlier or later.
      const bool master_failing = partner_claims_master(now_s) && lasted(partner_unready_since_s_, now_s) &&
                                  while_master_unready_.periods >= 2 * config_.takeover_periods;
      // A partner of higher priority that is still listening, or a ready
      // standby, becomes master itself (after settling, too); it gets three
      // takeover times from when the master fell silent or this unit became ready.
      const double waited_s = std::min(master_silent_s(now_s), now_s - ready_since_s_);
      const bool partner_will = partner_heard(now_s) && partner_outranks() &&
                                (partner_role_ == Role::listening || (partner_ready_ && waited_s <= 3 * window_s_));
      if ((master_silent || master_failing) && settled && !partner_will) {
        role_ = Role::master;
        took_over_ = master_seen_;
      }
      break;
    }
    case Role::master:
      // Frozen, or without its inputs or bus, for a takeover time: the partner
      // may rightly have taken over, and its claim wins whatever the
      // priorities. Forgotten once this unit has been ready again for longer
      // than the partner's claim takes to arrive.
      if (was_absent || lasted(unready_since_s_, now_s)) displaced_ = true;
      else if (ready && now_s - ready_since_s_ > 2 * window_s_) displaced_ = false;
      // A claim from a partner just back from a longer silence can be one it
      // sent before it stalled: it yields itself (it was displaced), unless
      // it still claims a takeover time later.
      const bool partner_back = now_s - partner_back_s_ < window_s_;
      if (partner_claims_master(now_s) && (displaced_ || (partner_outranks() && !partner_back))) {
        role_ = Role::standby;
        displaced_ = false;
      }
      break;
  }
  return role_;
}

}  // namespace brake::gateway
