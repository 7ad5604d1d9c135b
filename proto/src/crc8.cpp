#include "brake/proto/crc8.hpp"

#include <array>

namespace brake::proto {
namespace {

// Slicing by 8 (Kounavis and Berry): kTables[k][x] is the CRC register after
// byte x followed by k zero bytes, so eight bytes cost eight independent
// lookups instead of a chain of eight. A frame's E2E CRC covers nine bytes.
using Table = std::array<std::uint8_t, 256>;

constexpr std::array<Table, 8> make_tables() {
  std::array<Table, 8> tables{};
  for (unsigned i = 0; i < 256; ++i) {
    auto crc = static_cast<std::uint8_t>(i);
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
    tables[0][i] = crc;
  }
  for (std::size_t k = 1; k < tables.size(); ++k)
    for (unsigned i = 0; i < 256; ++i) tables[k][i] = tables[0][tables[k - 1][i]];
  return tables;
}

constexpr auto kTables = make_tables();

}  // namespace

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes, std::uint8_t start) noexcept {
  // Undo the final xor of a previous result so that calls chain (AUTOSAR semantics).
  auto crc = static_cast<std::uint8_t>(start ^ 0xFF);
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8)
    crc = kTables[7][crc ^ p[0]] ^ kTables[6][p[1]] ^ kTables[5][p[2]] ^ kTables[4][p[3]] ^
          kTables[3][p[4]] ^ kTables[2][p[5]] ^ kTables[1][p[6]] ^ kTables[0][p[7]];
  for (; n > 0; --n, ++p) crc = kTables[0][crc ^ *p];
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

}  // namespace brake::proto
