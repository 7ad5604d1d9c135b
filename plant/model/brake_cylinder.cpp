#include "brake/plant/brake_cylinder.hpp"

#include <cmath>
#include <stdexcept>

namespace brake::plant {

BrakeCylinder::BrakeCylinder(const CylinderParams& params, double dt_s)
    : p_(params),
      dead_steps_(static_cast<std::size_t>(std::lround(params.dead_time_s / dt_s))),
      valve_steps_(static_cast<std::size_t>(std::lround(params.valve_delay_s / dt_s))),
      fill_gain_(1 - std::exp(-dt_s / params.pilot_fill_tau_s)),
      exhaust_gain_(1 - std::exp(-dt_s / params.pilot_exhaust_tau_s)),
      cylinder_gain_(1 - std::exp(-dt_s / params.cylinder_tau_s)),
      dump_gain_(1 - std::exp(-dt_s / params.wsp_dump_tau_s)) {
  if (dead_steps_ >= kDelaySlots || valve_steps_ >= kDelaySlots) throw std::invalid_argument("dead time too long");
}

void BrakeCylinder::step(double target_pa, double measured_pilot_pa, bool wsp_dump) noexcept {
  // Local loop with a hold band: both valves closed while the reading is near the target.
  const double error = target_pa - measured_pilot_pa;
  const bool inflate = inflate_cmd_ ? error > p_.hold_band_close_pa : error > p_.hold_band_open_pa;
  const bool exhaust = exhaust_cmd_ ? error < -p_.hold_band_close_pa : error < -p_.hold_band_open_pa;
  valve_actions_ += (inflate && !inflate_cmd_) + (exhaust && !exhaust_cmd_);
  inflate_cmd_ = inflate;
  exhaust_cmd_ = exhaust;

  // The valves act after their switching delay.
  const std::size_t now = head_;
  valve_history_[now] = static_cast<std::uint8_t>(inflate | (exhaust << 1));
  const auto valves = valve_history_[(now + kDelaySlots - valve_steps_) % kDelaySlots];
  if ((valves & 1) && !inflate_failed_) pilot_ += (p_.supply_pa - pilot_) * fill_gain_;
  if (valves & 2) pilot_ -= pilot_ * exhaust_gain_;

  // The cylinder follows the pilot pressure of one dead time ago.
  pilot_history_[now] = pilot_;
  const double delayed_pilot = pilot_history_[(now + kDelaySlots - dead_steps_) % kDelaySlots];
  head_ = (now + 1) % kDelaySlots;
  if (wsp_dump) {
    cylinder_ -= cylinder_ * dump_gain_;
  } else {
    cylinder_ += (delayed_pilot - cylinder_) * cylinder_gain_;
  }
  cylinder_ -= cylinder_ * leak_gain_;
}

void BrakeCylinder::set_leak(double per_s, double dt_s) noexcept { leak_gain_ = 1 - std::exp(-per_s * dt_s); }

}  // namespace brake::plant
