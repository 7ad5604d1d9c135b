#include <gtest/gtest.h>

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
}

TEST(Crc8SaeJ1850, ChainedCallsEqualOneCall) {
  const auto whole = bp::crc8_sae_j1850(bytes("123456789"));
  const auto first = bp::crc8_sae_j1850(bytes("1234"));
  EXPECT_EQ(bp::crc8_sae_j1850(bytes("56789"), first), whole);
}
