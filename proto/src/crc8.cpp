#include "brake/proto/crc8.hpp"

#include <array>

namespace brake::proto {
namespace {

constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    auto crc = static_cast<std::uint8_t>(i);
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
    table[i] = crc;
  }
  return table;
}

constexpr auto kTable = make_table();

}  // namespace

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes, std::uint8_t start) noexcept {
  // Undo the final xor of a previous result so that calls chain (AUTOSAR semantics).
  std::uint8_t crc = static_cast<std::uint8_t>(start ^ 0xFF);
  for (std::uint8_t b : bytes) crc = kTable[crc ^ b];
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

}  // namespace brake::proto
