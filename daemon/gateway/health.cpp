#include "brake/gateway/health.hpp"

#include "brake/proto/catalogue.hpp"

namespace brake::gateway {

void Health::frame_rejected(double now_s) noexcept {
  ++counters_.rejected_frames;
  last_rejected_s_ = now_s;
}

void Health::overrun(std::uint64_t missed_periods, double now_s) noexcept {
  counters_.overruns += missed_periods;
  last_overrun_s_ = now_s;
}

void Health::bus_error(bool bus_off, bool restarted, double now_s) noexcept {
  ++counters_.bus_errors;
  last_bus_error_s_ = now_s;
  if (bus_off && !bus_off_) ++counters_.bus_offs;
  if (bus_off) bus_off_ = true;
  if (restarted) bus_off_ = false;
}

void Health::tx_dropped(double now_s) noexcept {
  ++counters_.tx_dropped;
  last_tx_drop_s_ = now_s;
}

void Health::interface_up(bool reopened) noexcept {
  interface_down_ = false;
  bus_off_ = false;
  if (reopened) ++counters_.restarts;
}

std::uint16_t Health::fault_flags(const control::Faults& f, double now_s) const noexcept {
  namespace bp = brake::proto;
  auto recent = [now_s](double t) { return now_s - t < kLatchS; };
  std::uint16_t flags = 0;
  auto set = [&flags](bool on, bp::FaultBit bit) { if (on) flags = static_cast<std::uint16_t>(flags | bit); };
  set(f.command_stale, bp::fault_command_stale);
  set(f.speed_stale, bp::fault_speed_stale);
  set(f.pressure_stale, bp::fault_pressure_stale);
  set(f.load_stale, bp::fault_load_stale);
  set(f.ed_stale, bp::fault_ed_stale);
  set(f.output_limited, bp::fault_output_limited);
  set(f.decel_shortfall, bp::fault_decel_shortfall);
  set(f.decel_excess, bp::fault_decel_excess);
  set(f.load_implausible, bp::fault_load_implausible);
  set(f.bogie_fault, bp::fault_bogie_fault);
  set(recent(last_rejected_s_), bp::fault_frame_rejected);
  set(recent(last_bus_error_s_), bp::fault_bus_error);
  set(bus_off_, bp::fault_bus_off);
  set(interface_down_, bp::fault_interface_down);
  set(recent(last_overrun_s_), bp::fault_overrun);
  set(recent(last_tx_drop_s_), bp::fault_tx_dropped);
  return flags;
}

}  // namespace brake::gateway
