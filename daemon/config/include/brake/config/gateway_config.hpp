#pragma once
// brake-gatewayd's configuration: one TOML file (schema in
// systemd/brake-gateway.toml, which is also the installed default). Every
// key is optional; what is left out is the paper's test train.
#include <filesystem>
#include <string>
#include <string_view>

#include "brake/config/toml_reader.hpp"
#include "brake/control/train_config.hpp"
#include "brake/gateway/input_image.hpp"

namespace brake::config {

struct Realtime {
  int priority = 80;         // SCHED_FIFO priority 1..99; 0 keeps SCHED_OTHER
  int cpu = -1;              // pin the loop's thread to this CPU; -1 leaves it free
  bool lock_memory = true;   // mlockall(MCL_CURRENT | MCL_FUTURE)
};

// The event recorder (diagnosis.md): kept in the state directory's recordings/.
struct Recorder {
  bool enabled = true;
  double before_s = 20;       // bus history kept ahead of a trigger
  double after_s = 10;        // and recorded after it
  int max_files = 20;         // the oldest recordings go first
  double max_total_mib = 200;
};

struct GatewayConfig {
  std::string interface = "can0";
  Realtime realtime;
  Recorder recorder;
  gateway::Timeouts timeouts;
  control::Config control = control::paper_test_train();
};

// Throws ConfigError "FILE:LINE: KEY: what is wrong" (the line where the
// document has the key). Checks everything control::validate() checks.
GatewayConfig parse_gateway_config(std::string_view toml_text, const std::string& file_name);
GatewayConfig load_gateway_config(const std::filesystem::path& file);

}  // namespace brake::config
