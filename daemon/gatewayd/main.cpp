// brake-gatewayd: the brake gateway daemon.
//   brake-gatewayd --config FILE [--interface IFACE] [--mode nominal|decel|pi|adaptive] [--check-config]
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include <CLI/CLI.hpp>

#include "brake/config/gateway_config.hpp"
#include "brake/runtime/logging.hpp"
#include "brake/runtime/realtime.hpp"
#include "gateway_service.hpp"

namespace {

constexpr const char* kDefaultConfig = "/etc/brake-gateway/brake-gateway.toml";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brake-gatewayd: closed-loop deceleration control of metro train brakes on SocketCAN", "brake-gatewayd"};
  app.set_version_flag("--version", BRAKE_VERSION);
  std::string config_file = kDefaultConfig, interface, mode;
  bool check_only = false, verbose = false;
  // systemd's StateDirectory= sets STATE_DIRECTORY (a list when it names several).
  const char* state_env = std::getenv("STATE_DIRECTORY");
  std::string state_directory = state_env ? std::string(state_env).substr(0, std::string(state_env).find(':')) : "";
  app.add_option("--config", config_file, "Configuration file (TOML)")->capture_default_str();
  app.add_option("--interface", interface, "CAN interface, overriding can.interface");
  app.add_option("--mode", mode, "Control mode, overriding control.mode")
      ->check(CLI::IsMember(std::vector<std::string>(brake::control::kModeNames.begin(), brake::control::kModeNames.end())));
  app.add_option("--state-dir", state_directory,
                 "Where the fault memory is kept (default: $STATE_DIRECTORY; none: in RAM only)");
  app.add_flag("--check-config", check_only, "Validate the configuration and exit");
  app.add_flag("-v,--verbose", verbose, "Debug logging");
  CLI11_PARSE(app, argc, argv);

  brake::config::GatewayConfig config;
  try {
    config = brake::config::load_gateway_config(config_file);
  } catch (const brake::config::ConfigError& e) {
    std::fprintf(stderr, "brake-gatewayd: %s\n", e.what());
    return 2;
  }
  if (!interface.empty()) config.interface = interface;
  if (!mode.empty()) config.control.control.mode = *brake::control::mode_from_name(mode);
  if (check_only) {
    // A bad secret is a warning, not an error: the brake never waits for the diagnosis's secret.
    if (config.uds.enabled && !config.uds.secret_file.empty()) {
      if (const auto secret = brake::config::read_secret_file(config.uds.secret_file); !secret.problem.empty())
        std::fprintf(stderr, "brake-gatewayd: warning: %s: uds.secret_file: %s; UDS SecurityAccess will be unavailable\n",
                     config_file.c_str(), secret.problem.c_str());
    }
    const std::size_t cars = config.control.train.car_count;
    std::printf("%s: ok (%zu car%s, interface %s, period %.0f ms)\n", config_file.c_str(), cars, cars == 1 ? "" : "s",
                config.interface.c_str(), config.control.control.period_s * 1e3);
    return 0;
  }

  auto log = brake::runtime::make_logger("brake-gatewayd", verbose);
  try {
    boost::asio::io_context io(1);
    brake::runtime::prepare_helper_threads();
    brake::gatewayd::GatewayService service(io, config, *log, state_directory);
    for (const auto& warning : brake::runtime::apply_realtime(
             {config.realtime.priority, config.realtime.cpu, config.realtime.lock_memory}))
      log->warn("{}", warning);
    boost::asio::signal_set signals(io, SIGTERM, SIGINT);
    signals.async_wait([&](const boost::system::error_code& error, int signal) {
      if (error) return;
      log->info("signal {}: going offline", signal);
      service.stop();
      io.stop();
    });
    service.start();
    io.run();
    const auto& c = service.counters();
    log->info("stopped after {} periods; heap allocations in the running loop: {}; overruns {}, rejected frames {}, "
              "bus errors {}, bus-off {}, dropped frames {}, socket reopenings {}, worst wake-up latency {} us, "
              "late periods {}",
              service.periods(), service.loop_allocations(), c.overruns, service.rejected_frames(), c.bus_errors,
              c.bus_offs, c.tx_dropped, c.restarts, std::lround(service.worst_latency_s() * 1e6),
              service.late_periods());
  } catch (const std::system_error& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
