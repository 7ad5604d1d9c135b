#pragma once
// One bogie's electro-pneumatic brake as a bogie unit drives it. The bogie
// unit's local loop opens inflate or exhaust valves on a small pilot volume
// whenever its own (possibly erring) pressure reading leaves a hold band around
// the target; a relay valve makes the cylinder follow the pilot pressure after
// a dead time and with a fill lag. The wheel-slide protection dumps the
// cylinder directly. Every valve opening is counted (paper Table 4).
#include <array>
#include <cstdint>

namespace brake::plant {

struct CylinderParams {
  double supply_pa = 900e3;        // brake reservoir
  double pilot_fill_tau_s = 1.0;   // pilot volume through the inflate valve
  double pilot_exhaust_tau_s = 0.7;
  double valve_delay_s = 0.02;     // solenoid switching
  double dead_time_s = 0.3;        // relay valve and piping to the cylinder
  double cylinder_tau_s = 0.45;    // fill/exhaust lag: 90% of a full-service step in about 1.6 s
  double hold_band_open_pa = 10e3; // valve opens when the reading is this far from target
  double hold_band_close_pa = 3e3; // and closes again this close to it
  double wsp_dump_tau_s = 0.25;
};

class BrakeCylinder {
 public:
  static constexpr std::size_t kDelaySlots = 1024;  // covers dead times up to 1 s at 1 ms

  explicit BrakeCylinder(const CylinderParams& params = {}, double dt_s = 0.001);
  // One integration step. measured_pa is the bogie unit's own sensor reading
  // of the pilot pressure; wsp_dump overrides the loop.
  void step(double target_pa, double measured_pilot_pa, bool wsp_dump) noexcept;

  // Faults of the real train: from now on the cylinder loses `per_s` of its
  // pressure every second (the relay valve makes some of it up), or the
  // inflate valve no longer opens (the bogie is cut out).
  void set_leak(double per_s, double dt_s = 0.001) noexcept;
  void fail_inflate_valve() noexcept { inflate_failed_ = true; }

  double pressure_pa() const noexcept { return cylinder_; }
  double pilot_pa() const noexcept { return pilot_; }
  std::uint32_t valve_actions() const noexcept { return valve_actions_; }

 private:
  CylinderParams p_;
  double pilot_ = 0;
  double cylinder_ = 0;
  bool inflate_cmd_ = false, exhaust_cmd_ = false;
  bool inflate_failed_ = false;
  double leak_gain_ = 0;
  std::uint32_t valve_actions_ = 0;
  std::array<double, kDelaySlots> pilot_history_{};
  std::array<std::uint8_t, kDelaySlots> valve_history_{};
  std::size_t head_ = 0;
  std::size_t dead_steps_, valve_steps_;
  // 1 - exp(-dt/tau) of each first-order lag, once: the step runs 1000 times a simulated second.
  double fill_gain_, exhaust_gain_, cylinder_gain_, dump_gain_;
};

}  // namespace brake::plant
