#include "brake/gateway/gateway.hpp"

#include "brake/proto/codec.hpp"

namespace brake::gateway {
namespace {

namespace bp = brake::proto;
// The control core and the protocol are independent; here they meet, so their train sizes must agree.
static_assert(bp::kMaxCars == control::kMaxCars && bp::kBogiesPerCar == control::kBogiesPerCar &&
              bp::kAxlesPerBogie == control::kAxlesPerBogie);

// The wire's counters are 8 bits wide and wrap.
double wrapping(std::uint64_t count) { return static_cast<double>(count % 256); }

}  // namespace

bp::GatewayMode wire_mode(control::Mode mode) noexcept {
  switch (mode) {
    case control::Mode::nominal: return bp::GatewayMode::nominal;
    case control::Mode::decel: return bp::GatewayMode::decel;
    case control::Mode::pi: return bp::GatewayMode::pi;
    case control::Mode::adaptive: return bp::GatewayMode::adaptive;
  }
  return bp::GatewayMode::nominal;
}

Gateway::Gateway(const control::Config& config, const Timeouts& timeouts, const RedundancyConfig& redundancy)
    : controller_(config),
      inputs_(controller_.config().train, timeouts),
      redundancy_(redundancy, controller_.config().control.period_s),
      startup_s_(4 * timeouts.feedback_s) {}

void Gateway::receive(const proto::Frame& frame, double now_s) noexcept {
  if (const auto a = bp::find_address(frame.id, frame.extended); a && a->message->sender == bp::Sender::gateway)
    return receive_gateway_frame(frame, now_s);
  const auto before = inputs_.rejections().total();
  if (inputs_.receive(frame, now_s)) redundancy_.train_heard();
  if (inputs_.rejections().total() != before) health_.frame_rejected(now_s);
}

// Another gateway's frame (SocketCAN never gives a socket its own): the
// partner's, or a foreign master's.
void Gateway::receive_gateway_frame(const proto::Frame& frame, double now_s) noexcept {
  bp::Decoded d;
  if (inputs_.count_failed(bp::unpack(frame, d))) return health_.frame_rejected(now_s);
  switch (d.message->kind) {
    case bp::MessageKind::car_target: {
      namespace t = bp::car_target;
      redundancy_.car_target_seen(now_s);
      partner_.target_pressure_pa[bp::bogie_instance(d.instance, 0)] = d.values[t::bogie1_target_pressure];
      partner_.target_pressure_pa[bp::bogie_instance(d.instance, 1)] = d.values[t::bogie2_target_pressure];
      partner_.car_target_counters[d.instance] = d.counter;
      partner_.car_target_seen[d.instance] = true;
      break;
    }
    case bp::MessageKind::gateway_status:
      if (d.instance == redundancy_.config().node) break;  // a foreign one: its supervision tells
      partner_.beta_hat_final = d.values[bp::gateway_status::beta_hat_final];
      if (static_cast<bp::GatewayMode>(d.values[bp::gateway_status::mode]) == bp::GatewayMode::offline)
        redundancy_.partner_offline();
      break;
    case bp::MessageKind::gateway_supervision: {
      namespace u = bp::gateway_supervision;
      redundancy_.supervision_seen(d.instance, static_cast<Role>(d.values[u::role]),
                                   static_cast<std::uint8_t>(d.values[u::priority]), d.values[u::ready] != 0, now_s);
      break;
    }
    default: break;
  }
}

// The bogies follow the master's targets, not this unit's own.
void Gateway::follow_master() noexcept {
  for (std::size_t c = 0; c < control::kMaxCars; ++c)
    if (partner_.car_target_seen[c])
      for (std::size_t side = 0; side < bp::kBogiesPerCar; ++side) {
        const auto b = bp::bogie_instance(c, side);
        controller_.follow(b, partner_.target_pressure_pa[b]);
      }
}

// Bumpless: the master's last targets are where the rate limit starts from, its
// correction is where the estimator's output continues, and each car's alive
// counter goes on from the master's, so the bogie units accept the first frame.
void Gateway::take_over() noexcept {
  controller_.adopt_correction(partner_.beta_hat_final);
  follow_master();
  for (std::size_t c = 0; c < control::kMaxCars; ++c)
    if (partner_.car_target_seen[c])
      car_target_counters_[c] = static_cast<std::uint8_t>((partner_.car_target_counters[c] + 1) % bp::kCounterModulo);
}

bp::Frame Gateway::status_frame(const control::Status& s, bool offline) noexcept {
  namespace g = bp::gateway_status;
  std::array<double, g::count> v{};
  v[g::mode] = static_cast<double>(offline ? bp::GatewayMode::offline : wire_mode(s.mode));
  v[g::beta_hat] = s.beta_hat;
  v[g::beta_hat_final] = s.beta_hat_final;
  v[g::target_decel] = s.target_decel_mps2;
  v[g::measured_decel] = s.measured_decel_mps2;
  v[g::brake_active] = s.brake_active ? 1 : 0;
  v[g::degraded] = s.degraded ? 1 : 0;
  return bp::pack_next(bp::spec(bp::MessageKind::gateway_status), redundancy_.config().node, status_counter_, v);
}

std::span<const proto::Frame> Gateway::step(double now_s) noexcept {
  // Could this unit be master: it hears the train (so a silent master is the
  // master's failure, not its own bus's) and its interface is up.
  const auto& r = redundancy_.config();
  const bool hears_train = now_s - inputs_.last_accepted_s() <= controller_.config().control.period_s * r.takeover_periods;
  const bool ready = hears_train && !(fault_flags_ & (bp::fault_interface_down | bp::fault_bus_off));
  redundancy_.step(now_s, ready);
  if (redundancy_.took_over()) take_over();
  else if (redundancy_.role() == Role::standby) follow_master();

  const auto& out = controller_.step(inputs_.snapshot(now_s));
  const auto& train = controller_.config().train;
  // Started while the bogie units brake on their local backup (a restart by
  // systemd), the first targets start from their cylinders: none go out
  // before every cylinder has been read, or the start-up time has passed.
  if (first_step_s_ < 0) first_step_s_ = now_s;
  const bool started = controller_.started() || now_s - first_step_s_ >= startup_s_;
  std::size_t n = 0;
  for (std::size_t c = 0; c < train.car_count && started && redundancy_.sends_targets(); ++c) {
    namespace t = bp::car_target;
    std::array<double, t::count> v{};
    v[t::bogie1_target_pressure] = out.target_pressure_pa[bp::bogie_instance(c, 0)];
    v[t::bogie2_target_pressure] = out.target_pressure_pa[bp::bogie_instance(c, 1)];
    v[t::ed_force_request] = out.ed_request_n[c];
    v[t::emergency] = out.emergency ? 1 : 0;
    v[t::node] = r.node;
    frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::car_target), c, car_target_counters_[c], v);
  }
  frames_[n++] = status_frame(out.status, false);

  fault_flags_ = health_.fault_flags(out.status.faults, now_s);
  const auto& k = health_.counters();
  namespace h = bp::gateway_health;
  std::array<double, h::count> v{};
  v[h::fault_flags] = fault_flags_;
  v[h::rejected_frames] = wrapping(k.rejected_frames);
  v[h::overruns] = wrapping(k.overruns);
  v[h::bus_errors] = wrapping(k.bus_errors);
  v[h::tx_dropped] = wrapping(k.tx_dropped);
  v[h::restarts] = wrapping(k.restarts);
  frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::gateway_health), r.node, health_counter_, v);

  namespace u = bp::gateway_supervision;
  std::array<double, u::count> sv{};
  sv[u::failed_bogies] = out.status.failed_bogies;
  sv[u::decel_error] = out.status.decel_error_mps2;
  sv[u::load_ratio] = out.status.load_ratio;
  sv[u::holding_brake] = out.status.holding_brake ? 1 : 0;
  sv[u::rollback] = out.status.rollback ? 1 : 0;
  sv[u::node] = r.node;
  sv[u::role] = static_cast<double>(redundancy_.role());
  sv[u::priority] = r.enabled ? r.priority : 0;
  sv[u::foreign_master] = redundancy_.foreign_master() ? 1 : 0;
  sv[u::ready] = ready ? 1 : 0;
  frames_[n++] = bp::pack_next(bp::spec(bp::MessageKind::gateway_supervision), r.node, supervision_counter_, sv);
  return {frames_.data(), n};
}

proto::Frame Gateway::offline_status() noexcept { return status_frame(controller_.outputs().status, true); }

}  // namespace brake::gateway
