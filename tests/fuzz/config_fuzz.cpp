// libFuzzer: the gateway configuration parser on any text. It may only
// accept or throw ConfigError; an accepted configuration must be valid.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "brake/config/gateway_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto config = brake::config::parse_gateway_config(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    if (!brake::control::validate(config.control).empty()) std::abort();
  } catch (const brake::config::ConfigError&) {
  }
  return 0;
}
