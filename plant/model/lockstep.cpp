#include "brake/plant/lockstep.hpp"

#include <cmath>

#include "brake/gateway/gateway.hpp"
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
  Targets targets;
  for (long step_in_period = 0; !train.stopped() && train.time_s() < scenario.time_limit_s; ++step_in_period) {
    if (step_in_period == steps_per_period) step_in_period = 0;
    if (step_in_period == 0) {
      // One bus period: the train's frames reach the gateway, its frames reach the train.
      const double now = train.time_s();
      for (const auto& frame : bus.frames(train, true)) gateway.receive(frame, now);
      for (const auto& frame : gateway.step(now)) bus.receive(frame, now);
      targets = bus.targets(now);
      if (keep_trace) {
        const auto& s = gateway.outputs().status;
        result.trace.push_back({now, train.speed_mps(), train.decel_mps2(), train.target_decel_mps2(), s.beta_hat,
                                s.beta_hat_final});
      }
    }
    train.step(targets);
    metrics.sample(train);
  }
  result.metrics = metrics.result(train);
  return result;
}

}  // namespace brake::plant
