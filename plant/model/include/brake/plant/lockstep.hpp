#pragma once
// brake-sim's core: the plant and the very controller of the daemon in one
// loop, the controller stepping every control period on what the bus would
// carry (sensor values at the wire's resolution).
#include <vector>

#include "brake/control/controller.hpp"
#include "brake/plant/metrics.hpp"
#include "brake/plant/scenario.hpp"

namespace brake::plant {

struct TracePoint {
  double time_s, speed_mps, decel_mps2, target_decel_mps2, beta_hat, beta_hat_final;
};

struct RunResult {
  Metrics metrics;
  std::vector<TracePoint> trace;  // one point per control period when asked for
};

// The controller's inputs as the gateway would decode them from the plant's frames.
control::Inputs gateway_inputs(const TrainModel& train, const Scenario& scenario, std::size_t cars);

RunResult run_lockstep(const Scenario& scenario, control::Mode mode, const control::Config& config,
                       bool keep_trace = false);

}  // namespace brake::plant
