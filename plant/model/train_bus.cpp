#include "brake/plant/train_bus.hpp"

#include "brake/proto/codec.hpp"

namespace brake::plant {
namespace {

namespace bp = brake::proto;

constexpr double kNever = -std::numeric_limits<double>::infinity();

bp::BrakeMode wire_mode(control::Demand d) {
  switch (d) {
    case control::Demand::release: return bp::BrakeMode::release;
    case control::Demand::service: return bp::BrakeMode::service;
    case control::Demand::fast: return bp::BrakeMode::fast;
    case control::Demand::emergency: return bp::BrakeMode::emergency;
    case control::Demand::ato: return bp::BrakeMode::ato;
  }
  return bp::BrakeMode::emergency;
}

}  // namespace

TrainBus::TrainBus(const control::TrainConfig& train, const Scenario& scenario) noexcept
    : train_(&train), scenario_(&scenario) {
  target_time_s_.fill(kNever);
}

std::span<const proto::Frame> TrainBus::frames(const TrainModel& model, bool braking) noexcept {
  std::size_t n = 0;
  {
    namespace s = bp::brake_command;
    std::array<double, s::count> v{};
    const bool demand = braking && !model.demand_released();
    v[s::brake_mode] = static_cast<double>(wire_mode(demand ? scenario_->demand : control::Demand::release));
    v[s::traction_request] = model.traction_requested() ? 1 : 0;
    v[s::service_level] = 100 * scenario_->service_level;
    v[s::ato_target_decel] = braking ? model.target_decel_mps2() : 0.0;
    frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::brake_command), 0, command_counter_, v);
  }
  for (std::size_t b = 0; b < train_->bogie_count(); ++b) {
    namespace s = bp::bogie_feedback;
    const auto& r = model.bogie_readings()[b];
    std::array<double, s::count> v{};
    v[s::axle1_speed] = r.axle_speed_mps[0];
    v[s::axle2_speed] = r.axle_speed_mps[1];
    v[s::cylinder_pressure] = r.cylinder_pressure_pa;
    v[s::load_pressure] = r.load_pressure_pa;
    v[s::axle1_slide] = r.sliding[0] ? 1 : 0;
    v[s::axle2_slide] = r.sliding[1] ? 1 : 0;
    v[s::backup_active] = r.backup_active ? 1 : 0;
    frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::bogie_feedback), b, bogie_counters_[b], v);
  }
  for (std::size_t c = 0; c < train_->car_count; ++c) {
    if (!train_->cars[c].motor) continue;
    namespace s = bp::ed_feedback;
    const auto& r = model.ed_readings()[c];
    std::array<double, s::count> v{};
    v[s::ed_force_achieved] = r.achieved_n;
    v[s::ed_force_available] = r.available_n;
    v[s::ed_fault] = r.fault ? 1 : 0;
    v[s::tractive_effort] = r.tractive_n;
    frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::ed_feedback), c, ed_counters_[c], v);
  }
  return {frames_.data(), n};
}

void TrainBus::receive(const proto::Frame& frame, double now_s) noexcept {
  const auto address = bp::find_address(frame.id, frame.extended);
  if (!address || address->message->sender != bp::Sender::gateway) return;
  bp::Decoded d;
  if (bp::unpack(frame, d) != bp::FrameError::none) {
    ++rejected_;
    return;
  }
  if (d.message->kind == bp::MessageKind::gateway_status) {
    namespace s = bp::gateway_status;
    gateways_[d.instance] = {static_cast<int>(d.values[s::mode]), d.values[s::beta_hat], d.values[s::beta_hat_final]};
    return;
  }
  if (d.message->kind == bp::MessageKind::gateway_health) {
    faults_seen_ |= static_cast<std::uint16_t>(d.values[bp::gateway_health::fault_flags]);
    return;
  }
  if (d.message->kind == bp::MessageKind::gateway_supervision) {
    namespace s = bp::gateway_supervision;
    bogies_failed_seen_ |= static_cast<std::uint16_t>(d.values[s::failed_bogies]);
    const auto role = static_cast<bp::GatewayRole>(d.values[s::role]);
    if (role != bp::GatewayRole::master && role != bp::GatewayRole::single) return;  // a standby's is not the train's
    master_node_ = d.instance;
    holding_now_ = d.values[s::holding_brake] != 0;
    holding_seen_ = holding_seen_ || holding_now_;
    rollback_seen_ = rollback_seen_ || d.values[s::rollback] != 0;
    return;
  }
  if (d.message->kind != bp::MessageKind::car_target || d.instance >= train_->car_count) return;
  const std::size_t car = d.instance;
  if (now_s - target_time_s_[car] > kTargetTimeoutS) target_checkers_[car].reset();
  if (!bp::accepted(target_checkers_[car].check(d.counter))) {
    ++rejected_;
    return;
  }
  namespace s = bp::car_target;
  target_time_s_[car] = now_s;
  targets_.pressure_pa[bp::bogie_instance(car, 0)] = d.values[s::bogie1_target_pressure];
  targets_.pressure_pa[bp::bogie_instance(car, 1)] = d.values[s::bogie2_target_pressure];
  targets_.ed_request_n[car] = d.values[s::ed_force_request];
  for (auto signal : {s::bogie1_target_pressure, s::bogie2_target_pressure})
    over_limit_ += d.values[signal] > train_->max_cylinder_pressure_pa;
}

Targets TrainBus::targets(double now_s) const noexcept {
  Targets t = targets_;
  t.fresh = true;
  for (std::size_t c = 0; c < train_->car_count; ++c) t.fresh = t.fresh && now_s - target_time_s_[c] <= kTargetTimeoutS;
  return t;
}

}  // namespace brake::plant
