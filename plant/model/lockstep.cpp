#include "brake/plant/lockstep.hpp"

#include <cmath>

#include "brake/gateway/gateway.hpp"
#include "brake/plant/can_bus_timing.hpp"
#include "brake/plant/train_bus.hpp"

namespace brake::plant {

RunResult run_lockstep(const Scenario& scenario, control::Mode mode, const config::GatewayConfig& config,
                       bool keep_trace) {
  const auto& g = train_of(scenario, config);
  control::Config c = g.control;
  c.control.mode = mode;
  gateway::Gateway gateway(c, g.timeouts);
  TrainModel train(c.train, scenario);
  TrainBus bus(c.train, scenario);
  MetricsRecorder metrics(c.train, scenario);
  RunResult result;
  const auto steps_per_period = static_cast<long>(std::lround(c.control.period_s / TrainModel::kStep));
  const auto gateway_step = static_cast<long>(std::lround(scenario.gateway_phase_s / TrainModel::kStep));
  if (gateway_step >= steps_per_period)
    throw ScenarioError(scenario.file + ": bus.gateway_phase_ms: must be shorter than the control period");
  CanBusTiming wire(scenario.bus_bitrate_bps);
  bool new_targets = false;
  auto deliver = [&](const proto::Frame& frame, CanBusTiming::To to, double at_s) {
    if (to == CanBusTiming::To::gateway) {
      gateway.receive(frame, at_s);
    } else {
      bus.receive(frame, at_s);
      new_targets = true;
    }
  };
  Targets targets;
  for (long step_in_period = 0; !train.finished() && train.time_s() < scenario.time_limit_s; ++step_in_period) {
    if (step_in_period == steps_per_period) step_in_period = 0;
    // The train's nodes send at the start of each period, the gateway at its
    // phase; what the wire has carried by now arrives first.
    const double now = train.time_s();
    if (step_in_period == 0)
      for (const auto& frame : bus.frames(train, true)) wire.send(frame, CanBusTiming::To::gateway, now);
    wire.deliver(now, deliver);
    if (step_in_period == gateway_step) {
      for (const auto& frame : gateway.step(now)) wire.send(frame, CanBusTiming::To::train, now);
      wire.deliver(now, deliver);
      if (keep_trace) {
        const auto& s = gateway.outputs().status;
        result.trace.push_back({now, train.speed_mps(), train.decel_mps2(), train.target_decel_mps2(), s.beta_hat,
                                s.beta_hat_final});
      }
    }
    // The bogie units take a target when it arrives and judge its age once a period.
    if (new_targets || step_in_period == 0) targets = bus.targets(now);
    new_targets = false;
    train.step(targets);
    metrics.sample(train);
  }
  record_outcome(result, metrics, bus, train);
  return result;
}

void record_outcome(RunResult& result, const MetricsRecorder& metrics, const TrainBus& bus, const TrainModel& train) {
  result.metrics = metrics.result(train);
  result.faults_raised = bus.faults_seen();
  result.bogies_failed = bus.bogies_failed_seen();
  result.bogies_faulty = train.faulty_bogies();
  result.ed_cars_tripped = train.tripped_ed_cars();
  result.holding_brake = bus.holding_seen();
  result.holding_at_end = bus.holding_now();
  result.rollback = bus.rollback_seen();
}

}  // namespace brake::plant
