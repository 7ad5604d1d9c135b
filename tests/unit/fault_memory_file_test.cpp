#include <gtest/gtest.h>

#include <vector>

#include "brake/diagnostics/fault_memory_file.hpp"

namespace bd = brake::diagnostics;
namespace bp = brake::proto;

namespace {

bd::FaultImage sample() {
  bd::FaultMemory m;
  m.begin_cycle({});
  bd::ActiveDtcs a;
  a[bp::dtc_index(bp::dtc_spec("decel_shortfall"), 0)] = true;
  a[bp::dtc_index(bp::dtc_spec("bogie_not_following"), 5)] = true;
  bd::Snapshot s;
  s.speed_mps = 17.25;
  s.mode = 2;
  s.target_decel_mps2 = 0.9;
  s.measured_decel_mps2 = 0.61;
  s.beta_hat = -0.125;
  s.bogie_count = 16;
  for (std::size_t b = 0; b < 16; ++b) {
    s.target_pressure_pa[b] = 1e3 * static_cast<double>(b);
    s.measured_pressure_pa[b] = s.target_pressure_pa[b] - 7;
  }
  m.update(a, s, {123.5, 1.7e9});
  m.update(a, s, {125.0, 1.7e9 + 1.5});
  return m.image();
}

std::vector<std::uint8_t> encoded(const bd::FaultImage& image) {
  bd::FaultFileBuffer buffer;
  const auto n = bd::encode_fault_file(image, buffer);
  return {buffer.begin(), buffer.begin() + static_cast<long>(n)};
}

}  // namespace

TEST(FaultMemoryFile, RoundTripsExactlyWithARecordPerDtc) {
  const auto image = sample();
  const auto bytes = encoded(image);
  EXPECT_EQ(bytes.size(), bd::kFaultFileMaxBytes);
  EXPECT_EQ(bytes.size(), bd::kFaultHeaderBytes + bp::kDtcCount * bd::kFaultRecordBytes + 4);
  const auto read = bd::decode_fault_file(bytes);
  ASSERT_EQ(read.error, "");
  EXPECT_EQ(read.image, image);
  EXPECT_EQ(read.skipped, 0u);
  EXPECT_EQ(bd::decode_fault_file(encoded(bd::FaultImage{})).error, "") << "an empty memory is a valid file";
}

TEST(FaultMemoryFile, EveryTruncationIsRefusedAndNothingOfItIsUsed) {
  const auto bytes = encoded(sample());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const auto read = bd::decode_fault_file(std::span(bytes.data(), n));
    ASSERT_NE(read.error, "") << "cut at " << n;
    EXPECT_EQ(read.image, bd::FaultImage{});
  }
}

TEST(FaultMemoryFile, AnyFlippedBitIsRefused) {
  const auto bytes = encoded(sample());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    auto bad = bytes;
    bad[i] ^= 0x10;
    EXPECT_NE(bd::decode_fault_file(bad).error, "") << "byte " << i;
  }
  auto bad = bytes;
  bad[bd::kFaultHeaderBytes + 10] ^= 1;
  EXPECT_EQ(bd::decode_fault_file(bad).error, "checksum mismatch (torn or corrupt)");
}

TEST(FaultMemoryFile, AFileOfANewerVersionIsRefusedWithBothVersions) {
  auto bytes = encoded(sample());
  bytes[4] = 2;
  EXPECT_EQ(bd::decode_fault_file(bytes).error, "written by a newer gateway (file version 2, this one reads 1)");
  bytes = encoded(sample());
  bytes[0] = 'X';
  EXPECT_EQ(bd::decode_fault_file(bytes).error, "not a fault memory file");
}
