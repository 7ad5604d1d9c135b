#include "brake/plant/lockstep.hpp"

#include <cmath>

#include "brake/proto/catalogue.hpp"

namespace brake::plant {
namespace {

namespace bp = brake::proto;
// The control core and the protocol are independent; where they meet, their train sizes must agree.
static_assert(bp::kMaxCars == control::kMaxCars && bp::kBogiesPerCar == control::kBogiesPerCar &&
              bp::kAxlesPerBogie == control::kAxlesPerBogie);

double wire(double value, const bp::SignalSpec& s) {
  const double q = std::round((value - s.offset) / s.factor) * s.factor + s.offset;
  return std::fmin(std::fmax(q, s.minimum), s.maximum);
}

}  // namespace

control::Inputs gateway_inputs(const TrainModel& train, const Scenario& scenario, std::size_t cars) {
  const auto& fb = bp::kBogieFeedbackSignals;
  const auto& ed = bp::kEdFeedbackSignals;
  control::Inputs in;
  in.command.demand = scenario.demand;
  in.command.service_level = scenario.service_level;
  in.command.ato_target_mps2 = wire(train.target_decel_mps2(), bp::kBrakeCommandSignals[bp::brake_command::ato_target_decel]);
  in.command.valid = true;
  for (std::size_t b = 0; b < cars * control::kBogiesPerCar; ++b) {
    const auto& r = train.bogie_readings()[b];
    auto& bogie = in.bogies[b];
    bogie.axle_speed_mps = {wire(r.axle_speed_mps[0], fb[bp::bogie_feedback::axle1_speed]),
                            wire(r.axle_speed_mps[1], fb[bp::bogie_feedback::axle2_speed])};
    bogie.sliding = r.sliding;
    bogie.cylinder_pressure_pa = wire(r.cylinder_pressure_pa, fb[bp::bogie_feedback::cylinder_pressure]);
    bogie.load_pressure_pa = wire(r.load_pressure_pa, fb[bp::bogie_feedback::load_pressure]);
    bogie.speed_valid = bogie.pressure_valid = bogie.load_valid = true;
  }
  for (std::size_t c = 0; c < cars; ++c) {
    const auto& r = train.ed_readings()[c];
    in.ed[c] = {wire(r.achieved_n, ed[bp::ed_feedback::ed_force_achieved]),
                wire(r.available_n, ed[bp::ed_feedback::ed_force_available]), false, true};
  }
  return in;
}

RunResult run_lockstep(const Scenario& scenario, control::Mode mode, const control::Config& config, bool keep_trace) {
  control::Config c = config;
  c.control.mode = mode;
  control::Controller controller(c);
  TrainModel train(c.train, scenario);
  MetricsRecorder metrics;
  RunResult result;
  const auto steps_per_period = static_cast<long>(std::lround(c.control.period_s / TrainModel::kStep));
  Targets targets;
  targets.fresh = true;
  for (long k = 0; !train.stopped() && train.time_s() < scenario.time_limit_s; ++k) {
    if (k % steps_per_period == 0) {
      const auto& out = controller.step(gateway_inputs(train, scenario, c.train.car_count));
      targets.pressure_pa = out.target_pressure_pa;
      targets.ed_request_n = out.ed_request_n;
      if (keep_trace)
        result.trace.push_back({train.time_s(), train.speed_mps(), train.decel_mps2(), train.target_decel_mps2(),
                                out.status.beta_hat, out.status.beta_hat_final});
    }
    train.step(targets);
    metrics.sample(train);
  }
  result.metrics = metrics.result(train);
  return result;
}

}  // namespace brake::plant
