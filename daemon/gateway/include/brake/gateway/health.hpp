#pragma once
// Faults and counters of the gateway as GatewayHealth reports them. Events
// (a rejected frame, an overrun, a bus error, a dropped frame) stay visible in
// the fault flags for one latch window after they happen, so a single event is
// seen on the bus and not only by whoever caught that one period. Pure.
#include <cstdint>
#include <limits>

#include "brake/control/controller.hpp"

namespace brake::gateway {

struct HealthCounters {
  std::uint64_t rejected_frames = 0;
  std::uint64_t overruns = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t bus_offs = 0;
  std::uint64_t tx_dropped = 0;
  std::uint64_t restarts = 0;
};

class Health {
 public:
  static constexpr double kLatchS = 1.0;

  void frame_rejected(double now_s) noexcept;
  void overrun(std::uint64_t missed_periods, double now_s) noexcept;
  // `bus_off` true when the error frame reports bus-off, `restarted` when the controller came back.
  void bus_error(bool bus_off, bool restarted, double now_s) noexcept;
  void tx_dropped(double now_s) noexcept;
  void interface_down() noexcept { interface_down_ = true; }
  void interface_up(bool reopened) noexcept;

  // proto::FaultBit flags at `now_s`, including the controller's own faults.
  std::uint16_t fault_flags(const control::Faults& control_faults, double now_s) const noexcept;
  const HealthCounters& counters() const noexcept { return counters_; }
  bool link_down() const noexcept { return interface_down_ || bus_off_; }

 private:
  static constexpr double kNever = -std::numeric_limits<double>::infinity();
  HealthCounters counters_;
  double last_rejected_s_ = kNever, last_overrun_s_ = kNever, last_bus_error_s_ = kNever, last_tx_drop_s_ = kNever;
  bool bus_off_ = false;
  bool interface_down_ = false;
};

}  // namespace brake::gateway
