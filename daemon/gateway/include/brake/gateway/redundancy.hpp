#pragma once
// Hot standby: which of two gateways on one bus sends CarTarget. Both run the
// full controller every period; only the master transmits targets. Each
// announces its node, role and priority in its own GatewaySupervision, and
// hears the other's and every CarTarget it did not send (SocketCAN does not
// loop a socket's own frames back to it). Pure: time is an argument.
//
//   listening --(listen time over, no master heard, no higher priority listening)--> master
//   listening --(a master, or a higher-priority unit, heard)--> standby
//   standby   --(no master frame, or a master that says it lost its inputs,
//               for the takeover time, the train heard in as many periods
//               after the master's last frame;
//               own inputs fresh for as long; a ready standby of higher
//               priority first)--> master
//   master    --(a master of higher priority heard for a takeover time, or
//               any master after this unit could not act for the takeover
//               time itself: frozen, or its inputs or bus gone)--> standby
// A unit whose inputs or bus are gone never becomes master.
#include <cstdint>
#include <limits>

#include "brake/proto/catalogue.hpp"

namespace brake::gateway {

// GatewaySupervision.role.
using Role = proto::GatewayRole;
const char* to_string(Role role) noexcept;

struct RedundancyConfig {
  bool enabled = false;
  std::uint8_t node = 0;      // 0 or 1: its status frames are 0x500 + 8 * node ..
  std::uint8_t priority = 1;  // 1..15, distinct per unit: the higher one stays master
  unsigned takeover_periods = 2;
  double listen_s = 0.1;      // at start-up, before a unit may become master
};

class Redundancy {
 public:
  // The listen time starts with the first step().
  Redundancy(const RedundancyConfig& config, double period_s) noexcept;

  // A CarTarget on the bus: another unit sent it.
  void car_target_seen(double now_s) noexcept;
  // An input frame of the train accepted: the bus is alive for this unit.
  void train_heard() noexcept;
  // A GatewaySupervision of another unit; `ready`: it could be master.
  void supervision_seen(std::uint8_t node, Role role, std::uint8_t priority, bool ready, double now_s) noexcept;
  // The other unit's last GatewayStatus says offline (it was stopped): no
  // need to wait out the takeover time.
  void partner_offline() noexcept;

  // Once per period, before the outputs go out. `ready`: this unit's inputs
  // are fresh and its bus is up, so that it could take over.
  Role step(double now_s, bool ready) noexcept;

  Role role() const noexcept { return role_; }
  bool sends_targets() const noexcept { return role_ == Role::single || role_ == Role::master; }
  // This step made it master from standby or listening: adopt the master's state.
  bool took_over() const noexcept { return took_over_; }
  // A CarTarget or gateway frame no configured partner could have sent, within the last second.
  bool foreign_master() const noexcept { return foreign_active_; }
  // How often that was found.
  std::uint64_t foreign_count() const noexcept { return foreign_count_; }
  const RedundancyConfig& config() const noexcept { return config_; }

 private:
  static constexpr double kNever = -std::numeric_limits<double>::infinity();
  static constexpr double kForeignLatchS = 1.0;
  bool partner_heard(double now_s) const noexcept { return now_s - partner_s_ <= window_s_; }
  bool partner_claims_master(double now_s) const noexcept { return now_s - partner_master_s_ <= window_s_; }
  double master_silent_s(double now_s) const noexcept {
    return now_s - (partner_master_s_ > car_target_s_ ? partner_master_s_ : car_target_s_);
  }
  bool master_heard(double now_s) const noexcept { return master_silent_s(now_s) <= window_s_; }
  // `since` is at least a takeover time ago (half a period of jitter allowed).
  bool lasted(double since_s, double now_s) const noexcept {
    return since_s != kNever && now_s - since_s >= window_s_ - 0.5 * period_s_;
  }
  bool partner_outranks() const noexcept;
  void foreign(double now_s) noexcept;

  RedundancyConfig config_;
  double period_s_;
  double window_s_;  // the takeover time
  double listen_until_s_ = kNever;
  Role role_;
  bool took_over_ = false;
  bool started_ = false;
  double last_step_s_ = kNever;

  double partner_s_ = kNever;         // its last supervision
  double partner_back_s_ = kNever;    // its first after a silence longer than the takeover time
  double partner_master_s_ = kNever;  // its last claim to be master
  bool master_seen_ = false;          // there was one: a takeover continues from it
  Role partner_role_ = Role::single;
  std::uint8_t partner_priority_ = 0;
  bool partner_ready_ = false;
  double ready_since_s_ = kNever;     // this unit could be master since then
  double unready_since_s_ = kNever;   // ... or could not
  bool displaced_ = false;            // a master that could not act for a takeover time
  double partner_unready_since_s_ = kNever;
  double car_target_s_ = kNever;      // the last CarTarget not sent by this unit
  // Periods in which the train was heard since an event of the master:
  // proof that a silence or a complaint of the master is not this unit's own.
  struct TrainHeard {
    bool heard = false;  // in this period, so far
    unsigned periods = 0;
    void reset() noexcept { heard = false, periods = 0; }
    void period_ended() noexcept {
      periods += heard;
      heard = false;
    }
  };
  TrainHeard after_master_;          // since the master's last frame
  TrainHeard while_master_unready_;  // since the master last said it is ready
  double unclaimed_target_s_ = kNever;  // a CarTarget with no master claim yet

  double foreign_s_ = kNever;
  bool foreign_active_ = false;
  std::uint64_t foreign_count_ = 0;
};

}  // namespace brake::gateway
