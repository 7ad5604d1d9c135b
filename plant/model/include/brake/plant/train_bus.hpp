#pragma once
// The train's side of the bus: the TCMS playing the scenario's brake command,
// the bogie units and traction units reporting the model's sensor readings,
// and the bogie units receiving their target pressures, which they consider
// stale (and brake on their local backup) after a timeout. Frames through the
// protocol codec, as on CAN. Pure: time is an argument, no heap.
#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include "brake/plant/train_model.hpp"
#include "brake/proto/catalogue.hpp"
#include "brake/proto/e2e.hpp"
#include "brake/proto/frame.hpp"

namespace brake::plant {

// What the last GatewayStatus said, for traces and reports.
struct GatewayView {
  int mode = -1;  // proto::GatewayMode; -1 before any status frame
  double beta_hat = 0;
  double beta_hat_final = 0;
};

class TrainBus {
 public:
  static constexpr std::size_t kMaxFrames = 1 + kMaxBogies + kMaxCars;
  static constexpr double kTargetTimeoutS = 0.025;  // 2.5 periods: backup within 3 periods of a lost gateway

  TrainBus(const control::TrainConfig& train, const Scenario& scenario) noexcept;

  // The frames the train sends this period: BrakeCommand (release while
  // `braking` is false), BogieFeedback per bogie, EdFeedback per motor car.
  std::span<const proto::Frame> frames(const TrainModel& model, bool braking) noexcept;
  // CarTarget frames are applied; GatewayStatus is remembered; the rest is ignored.
  void receive(const proto::Frame& frame, double now_s) noexcept;
  // The targets the bogie units act on at `now_s`: fresh only while every car's target is.
  Targets targets(double now_s) const noexcept;

  std::uint64_t rejected_frames() const noexcept { return rejected_; }
  // Accepted targets above the train's maximum cylinder pressure: a bogie unit clamps them; there should be none.
  std::uint64_t targets_over_limit() const noexcept { return over_limit_; }
  // Of the gateway that sends the targets (the master, with two on the bus).
  const GatewayView& gateway() const noexcept { return gateways_[master_node_]; }
  // Every GatewayHealth fault bit and every GatewaySupervision failed bogie seen so far, or-ed.
  std::uint16_t faults_seen() const noexcept { return faults_seen_; }
  std::uint16_t bogies_failed_seen() const noexcept { return bogies_failed_seen_; }
  // GatewaySupervision: the holding brake applied, a roll-back reported; the holding state of the last frame.
  bool rollback_seen() const noexcept { return rollback_seen_; }
  bool holding_seen() const noexcept { return holding_seen_; }
  bool holding_now() const noexcept { return holding_now_; }

 private:
  const control::TrainConfig* train_;
  const Scenario* scenario_;
  std::uint8_t command_counter_ = 0;
  std::array<std::uint8_t, kMaxBogies> bogie_counters_{};
  std::array<std::uint8_t, kMaxCars> ed_counters_{};
  std::array<proto::CounterChecker, kMaxCars> target_checkers_{};
  std::array<double, kMaxCars> target_time_s_{};
  Targets targets_{};
  std::uint64_t rejected_ = 0;
  std::uint64_t over_limit_ = 0;
  std::array<GatewayView, proto::kMaxGatewayNodes> gateways_{};
  std::size_t master_node_ = 0;
  std::uint16_t faults_seen_ = 0, bogies_failed_seen_ = 0;
  bool rollback_seen_ = false, holding_seen_ = false, holding_now_ = false;
  std::array<proto::Frame, kMaxFrames> frames_{};
};

}  // namespace brake::plant
