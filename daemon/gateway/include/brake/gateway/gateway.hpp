#pragma once
// One control period of the gateway as the daemon and brake-sim both run it:
// frames in (decoded, E2E-checked, timed out), the controller's step, frames
// out (CarTarget per car while it is master, GatewayStatus, GatewayHealth,
// GatewaySupervision of its node). Pure: no sockets, no clock, no heap after
// construction.
#include <array>
#include <cstdint>
#include <span>

#include "brake/control/controller.hpp"
#include "brake/gateway/health.hpp"
#include "brake/gateway/input_image.hpp"
#include "brake/gateway/redundancy.hpp"
#include "brake/proto/catalogue.hpp"
#include "brake/proto/frame.hpp"

namespace brake::gateway {

// GatewayStatus.mode of a control mode.
proto::GatewayMode wire_mode(control::Mode mode) noexcept;

class Gateway {
 public:
  static constexpr std::size_t kMaxOutputFrames = control::kMaxCars + 3;

  // Throws std::invalid_argument on an invalid configuration.
  Gateway(const control::Config& config, const Timeouts& timeouts, const RedundancyConfig& redundancy = {});
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  // A frame from the bus; a rejected input is counted in the health.
  void receive(const proto::Frame& frame, double now_s) noexcept;
  // One control period: the frames to send now.
  std::span<const proto::Frame> step(double now_s) noexcept;
  // The status frame to send last on shutdown: mode offline.
  proto::Frame offline_status() noexcept;

  Health& health() noexcept { return health_; }
  const Health& health() const noexcept { return health_; }
  const InputImage& inputs() const noexcept { return inputs_; }
  const control::Outputs& outputs() const noexcept { return controller_.outputs(); }
  const control::Config& config() const noexcept { return controller_.config(); }
  // GatewayHealth.fault_flags of the last step.
  std::uint16_t fault_flags() const noexcept { return fault_flags_; }
  const Redundancy& redundancy() const noexcept { return redundancy_; }

 private:
  // What this unit hears of the other gateway: the master's last targets and
  // counters, and its announced correction, to continue from at a takeover.
  struct Partner {
    std::array<double, control::kMaxBogies> target_pressure_pa{};
    std::array<std::uint8_t, control::kMaxCars> car_target_counters{};
    std::array<bool, control::kMaxCars> car_target_seen{};
    double beta_hat_final = 0;
  };
  void receive_gateway_frame(const proto::Frame& frame, double now_s) noexcept;
  void follow_master() noexcept;
  void take_over() noexcept;
  proto::Frame status_frame(const control::Status& status, bool offline) noexcept;

  control::Controller controller_;
  InputImage inputs_;
  Health health_;
  Redundancy redundancy_;
  Partner partner_;
  std::array<std::uint8_t, control::kMaxCars> car_target_counters_{};
  std::uint8_t status_counter_ = 0;
  std::uint8_t health_counter_ = 0;
  std::uint8_t supervision_counter_ = 0;
  std::uint16_t fault_flags_ = 0;
  double startup_s_;                 // targets wait this long at most for every cylinder's first reading
  double first_step_s_ = -1;
  std::array<proto::Frame, kMaxOutputFrames> frames_{};
};

}  // namespace brake::gateway
