// libFuzzer: the scenario parser on any text: accept or ScenarioError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "brake/plant/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    brake::plant::parse_scenario(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const brake::plant::ScenarioError&) {
  }
  return 0;
}
