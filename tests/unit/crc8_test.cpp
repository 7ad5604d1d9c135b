#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "brake/proto/crc8.hpp"

namespace bp = brake::proto;

namespace {
std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

TEST(Crc8SaeJ1850, CheckValueOf123456789Is0x4B) { EXPECT_EQ(bp::crc8_sae_j1850(bytes("123456789")), 0x4B); }

TEST(Crc8SaeJ1850, AutosarReferenceVectors) {
  // AUTOSAR SWS CRC library, CRC8 (SAE J1850) examples.
  const std::uint8_t zeros[] = {0x00, 0x00, 0x00, 0x00};
  const std::uint8_t v2[] = {0xF2, 0x01, 0x83};
  const std::uint8_t v3[] = {0x0F, 0xAA, 0x00, 0x55};
  EXPECT_EQ(bp::crc8_sae_j1850(zeros), 0x59);
  EXPECT_EQ(bp::crc8_sae_j1850(v2), 0x37);
  EXPECT_EQ(bp::crc8_sae_j1850(v3), 0x79);
  const std::uint8_t v4[] = {0x00, 0xFF, 0x55, 0x11};
  const std::uint8_t v5[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  const std::uint8_t v6[] = {0x92, 0x6B, 0x55};
  const std::uint8_t ones[] = {0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(bp::crc8_sae_j1850(v4), 0xB8);
  EXPECT_EQ(bp::crc8_sae_j1850(v5), 0xCB);
  EXPECT_EQ(bp::crc8_sae_j1850(v6), 0x8C);
  EXPECT_EQ(bp::crc8_sae_j1850(ones), 0x74);
}

// The table-driven CRC, eight bytes at a time, against the polynomial division
// bit by bit, for every length around the eight-byte steps.
TEST(Crc8SaeJ1850, EqualsBitwiseDivisionForEveryLength) {
  std::array<std::uint8_t, 40> data{};
  std::uint32_t x = 12345;
  for (auto& b : data) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 24);
  for (std::size_t n = 0; n <= data.size(); ++n) {
    std::uint8_t crc = 0xFF;
    for (std::size_t i = 0; i < n; ++i) {
      crc ^= data[i];
      for (int bit = 0; bit < 8; ++bit) crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
    }
    EXPECT_EQ(bp::crc8_sae_j1850(std::span(data).first(n)), crc ^ 0xFF) << n << " bytes";
  }
}

TEST(Crc8SaeJ1850, ChainedCallsEqualOneCall) {
  const auto whole = bp::crc8_sae_j1850(bytes("123456789"));
  const auto first = bp::crc8_sae_j1850(bytes("1234"));
  EXPECT_EQ(bp::crc8_sae_j1850(bytes("56789"), first), whole);
}
