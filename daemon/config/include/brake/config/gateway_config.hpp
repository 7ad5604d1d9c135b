#pragma once
// brake-gatewayd's configuration: one TOML file (schema in
// systemd/brake-gateway.toml, which is also the installed default). Every
// key is optional; what is left out is the paper's test train.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "brake/config/toml_reader.hpp"
#include "brake/control/train_config.hpp"
#include "brake/gateway/input_image.hpp"
#include "brake/gateway/redundancy.hpp"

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

// The UDS server (diagnosis.md) on a CAN_ISOTP socket of can.interface.
struct Uds {
  bool enabled = true;
  std::uint32_t request_id = 0x7E0;   // 11-bit CAN IDs: the tester sends on this one
  std::uint32_t response_id = 0x7E8;  // and the gateway answers on this one
  double session_timeout_s = 5;       // S3: the extended session ends without requests
  int padding = 0xCC;                 // every frame sent padded to 8 bytes with this byte; -1: not padded
  std::string secret_file;            // SecurityAccess secret (mode 0600); empty: no SecurityAccess, no clearing
};

struct GatewayConfig {
  std::string interface = "can0";
  Realtime realtime;
  Recorder recorder;
  Uds uds;
  gateway::RedundancyConfig redundancy;  // hot standby (operation.md); off: a single gateway
  std::uint32_t file_crc32 = 0;  // of the file's bytes, as zlib's crc32: which configuration runs (UDS 0x0100)
  gateway::Timeouts timeouts;
  control::Config control = control::paper_test_train();
};

// Throws ConfigError "FILE:LINE: KEY: what is wrong" (the line where the
// document has the key). Checks everything control::validate() checks.
GatewayConfig parse_gateway_config(std::string_view toml_text, const std::string& file_name);
GatewayConfig load_gateway_config(const std::filesystem::path& file);

// The SecurityAccess secret: the file's bytes without trailing white space, at
// least 16 of them, from a regular file no one but its owner may read or
// write (mode 0600 or 0400). `problem` says what is wrong, naming the file.
struct Secret {
  std::vector<std::uint8_t> bytes;
  std::string problem;
};
Secret read_secret_file(const std::filesystem::path& file);

}  // namespace brake::config
