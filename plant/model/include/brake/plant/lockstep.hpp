#pragma once
// brake-sim's core: the plant and the very gateway period of the daemon in one
// loop, exchanging every control period the frames the bus would carry.
#include <cstdint>
#include <vector>

#include "brake/config/gateway_config.hpp"
#include "brake/control/controller.hpp"
#include "brake/plant/metrics.hpp"
#include "brake/plant/scenario.hpp"

namespace brake::plant {

struct TracePoint {
  double time_s, speed_mps, decel_mps2, target_decel_mps2, beta_hat, beta_hat_final;
};

struct RunResult {
  Metrics metrics;
  // Every GatewayHealth fault bit raised in any period, and every bogie the
  // gateway failed (GatewaySupervision), or-ed over the run, as the bus carried them.
  std::uint16_t faults_raised = 0;
  std::uint16_t bogies_failed = 0;
  // What the train model made faulty by the end (TrainModel::faulty_bogies, tripped_ed_cars).
  std::uint16_t bogies_faulty = 0;
  std::uint16_t ed_cars_tripped = 0;
  bool holding_brake = false;      // applied at some time
  bool holding_at_end = false;     // still applied when the run ended
  bool rollback = false;           // reported at some time
  std::vector<TracePoint> trace;  // one point per control period when asked for
};

class TrainBus;
class TrainModel;
// A finished run's outcome, from what the bus carried and the train it ran: every field but the trace.
void record_outcome(RunResult& result, const MetricsRecorder& metrics, const TrainBus& bus, const TrainModel& train);

// The scenario on its own train (train.config) when it names one, else on `config`'s.
RunResult run_lockstep(const Scenario& scenario, control::Mode mode, const config::GatewayConfig& config,
                       bool keep_trace = false);

}  // namespace brake::plant
