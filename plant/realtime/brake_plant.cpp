// brake-plant: the train model of brake-sim, in real time on CAN. It plays
// the scenario's brake command as the TCMS, reports as the bogie and traction
// units, applies the target pressures it receives (the bogie units fall back
// to local backup braking when they go stale) and prints brake-sim's metrics
// at standstill.
//   brake-plant [--config FILE] [--interface IFACE] --scenario NAME|FILE [--json] [--csv FILE] [--plot FILE]
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cmath>
#include <csignal>
#include <iostream>
#include <system_error>

#include <CLI/CLI.hpp>

#include "brake/plant/metrics.hpp"
#include "brake/plant/train_bus.hpp"
#include "brake/proto/catalogue.hpp"
#include "brake/runtime/can_channel.hpp"
#include "brake/runtime/periodic_timer.hpp"
#include "report.hpp"

namespace bpl = brake::plant;
namespace bp = brake::proto;
namespace rt = brake::runtime;

namespace {

const char* mode_name(int gateway_mode) {
  for (const auto& v : bp::kGatewayModeNames)
    if (v.value == gateway_mode) return v.name.data();
  return "unknown";
}

class PlantRun {
 public:
  PlantRun(boost::asio::io_context& io, const std::string& interface, const brake::control::Config& config,
           const bpl::Scenario& scenario, double lead_in_s, bool keep_trace)
      : config_(config),
        scenario_(scenario),
        model_(config_.train, scenario_),
        bus_(config_.train, scenario_),
        metrics_(config_.train, scenario_),
        channel_(io, interface, {brake::socketcan::Filter::standard(0x400, 0x700), brake::socketcan::Filter::standard(0x500, 0x7FC)}, 0),
        timer_(io, std::chrono::nanoseconds(std::llround(config_.control.period_s * 1e9))),
        lead_in_s_(lead_in_s),
        keep_trace_(keep_trace),
        steps_per_period_(std::lround(config_.control.period_s / bpl::TrainModel::kStep)) {}

  void start(std::function<void()> done) {
    done_ = std::move(done);
    channel_.start([this](const brake::socketcan::Received& r, brake::socketcan::ReceiveResult result) {
      if (result == brake::socketcan::ReceiveResult::frame) bus_.receive(r.frame, rt::monotonic_s());
    });
    start_s_ = rt::monotonic_s();
    timer_.start([this](const rt::Tick& tick) { period(tick); });
  }

  void stop() { timer_.stop(); }
  const bpl::Metrics& metrics() const { return result_.metrics; }
  const bpl::RunResult& result() const { return result_; }
  const std::vector<bpl::TracePoint>& trace() const { return result_.trace; }
  // The mode the gateway reported most while braking.
  int gateway_mode() const {
    int best = -1;
    for (std::size_t m = 0; m < mode_periods_.size(); ++m)
      if (best < 0 || mode_periods_[m] > mode_periods_[static_cast<std::size_t>(best)]) best = static_cast<int>(m);
    return mode_periods_[static_cast<std::size_t>(best)] ? best : -1;
  }
  std::uint64_t missed_periods() const { return missed_; }
  std::uint64_t stale_periods() const { return stale_periods_; }
  std::uint64_t targets_over_limit() const { return bus_.targets_over_limit(); }

 private:
  void period(const rt::Tick& tick) {
    const double now = tick.woke_s();
    channel_.drain();
    missed_ += tick.expirations - 1;
    const bool braking = now - start_s_ >= lead_in_s_;
    if (braking) {
      // Late periods are caught up: the model's time stays the wall clock's.
      const auto targets = bus_.targets(now);
      if (!targets.fresh) ++stale_periods_;
      for (std::uint64_t p = 0; p < tick.expirations && !model_.finished(); ++p) {
        for (long k = 0; k < steps_per_period_ && !model_.finished(); ++k) {
          model_.step(targets);
          metrics_.sample(model_);
        }
      }
      const auto& g = bus_.gateway();
      if (g.mode >= 0 && static_cast<std::size_t>(g.mode) < mode_periods_.size())
        ++mode_periods_[static_cast<std::size_t>(g.mode)];
      if (keep_trace_ && !model_.has_stopped())
        result_.trace.push_back({model_.time_s(), model_.speed_mps(), model_.decel_mps2(), model_.target_decel_mps2(),
                                 g.beta_hat, g.beta_hat_final});
      if (model_.finished() || model_.time_s() >= scenario_.time_limit_s) {
        bpl::record_outcome(result_, metrics_, bus_, model_);
        timer_.stop();
        done_();
        return;
      }
    }
    for (const auto& frame : bus_.frames(model_, braking)) {
      if (channel_.send(frame) == brake::socketcan::SendResult::network_down && channel_.up()) channel_.mark_down();
    }
    if (!channel_.up()) channel_.try_reopen(now);
  }

  brake::control::Config config_;
  bpl::Scenario scenario_;
  bpl::TrainModel model_;
  bpl::TrainBus bus_;
  bpl::MetricsRecorder metrics_;
  rt::CanChannel channel_;
  rt::PeriodicTimer timer_;
  double lead_in_s_;
  bool keep_trace_;
  long steps_per_period_;
  double start_s_ = 0;
  std::uint64_t missed_ = 0;
  std::uint64_t stale_periods_ = 0;
  std::array<std::uint64_t, bp::kGatewayModeNames.size()> mode_periods_{};
  bpl::RunResult result_;
  std::function<void()> done_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brake-plant: the train model on CAN, in real time, against brake-gatewayd", "brake-plant"};
  app.set_version_flag("--version", BRAKE_VERSION);
  std::string interface, scenario_name, csv, plot, config_file;
  std::string scenario_dir = bpl::default_scenario_dir();
  double lead_in_s = 1.0;
  bool json = false;
  app.add_option("--config", config_file,
                 "The train of this brake-gatewayd configuration (default: the paper's test train)");
  app.add_option("--interface", interface, "CAN interface (default: the configuration's can.interface)");
  app.add_option("--scenario", scenario_name, "Scenario name (in --scenario-dir) or a scenario file")->required();
  app.add_option("--scenario-dir", scenario_dir, "Where scenario names are looked up");
  app.add_option("--lead-in", lead_in_s, "Seconds of coasting with brakes released before the scenario starts")
      ->check(CLI::Range(0.0, 60.0));
  app.add_flag("--json", json, "Print the metrics as one JSON object (brake-sim's keys)");
  app.add_option("--csv", csv, "Write the trace as CSV");
  app.add_option("--plot", plot, "Write an SVG plot of deceleration against time");
  CLI11_PARSE(app, argc, argv);

  bpl::Scenario scenario;
  brake::config::GatewayConfig config;
  try {
    scenario = bpl::find_scenario(scenario_name, scenario_dir);
    bpl::check_train(scenario, config_file);
    config = bpl::train_of(scenario, bpl::load_train(config_file));
  } catch (const bpl::ScenarioError& e) {
    std::cerr << "brake-plant: " << e.what() << "\n";
    return 2;
  }
  try {
    boost::asio::io_context io(1);
    PlantRun run(io, interface.empty() ? config.interface : interface, config.control, scenario, lead_in_s,
                 !csv.empty() || !plot.empty());
    boost::asio::signal_set signals(io, SIGTERM, SIGINT);
    bool interrupted = false;
    signals.async_wait([&](const boost::system::error_code& error, int) {
      if (error) return;
      interrupted = true;
      run.stop();
      io.stop();
    });
    run.start([&] { io.stop(); });
    io.run();
    if (interrupted) {
      std::cerr << "brake-plant: interrupted\n";
      return 130;
    }
    const std::string mode = mode_name(run.gateway_mode());
    if (!csv.empty()) bpl::write_csv(csv, run.trace());
    if (!plot.empty())
      bpl::write_plot(plot, scenario.name + " over CAN, gateway mode " + mode, {{mode, &run.trace()}});
    if (run.missed_periods()) std::cerr << "brake-plant: " << run.missed_periods() << " periods ran late\n";
    if (run.stale_periods())
      std::cerr << "brake-plant: " << run.stale_periods() << " periods braked on local backup (targets stale)\n";
    if (run.targets_over_limit())
      std::cerr << "brake-plant: " << run.targets_over_limit() << " target pressures above the maximum\n";
    if (json) std::cout << bpl::run_json(scenario.name, mode, run.result()).dump() << "\n";
    else std::cout << bpl::metrics_line(scenario.name, mode, run.metrics()) << "\n";
    return run.metrics().stopped ? 0 : 3;
  } catch (const std::system_error& e) {
    std::cerr << "brake-plant: " << e.what() << "\n";
    return 1;
  }
}
