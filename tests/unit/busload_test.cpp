#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "brake/proto/busload.hpp"

namespace bp = brake::proto;

TEST(Busload, FrameBitsMatchCanframelenWorstCase) {
  EXPECT_EQ(bp::worst_case_frame_bits(false, 8), 135u);
  EXPECT_EQ(bp::worst_case_frame_bits(true, 8), 160u);
  EXPECT_EQ(bp::worst_case_frame_bits(false, 0), 55u);
}

TEST(Busload, EightCarsAllMotorAt10msFitHalfOf1Mbit) {
  const auto b = bp::periodic_busload(8, 8, 0.010, 1e6);
  EXPECT_EQ(b.to_gateway.frames_per_period, 1u + 16u + 8u);
  EXPECT_EQ(b.from_gateway.frames_per_period, 8u + 3u);
  EXPECT_NEAR(b.total.load, 36 * 135 / 0.010 / 1e6, 1e-12);
  EXPECT_LE(b.total.load, 0.50);
}

TEST(Busload, PaperTrainAt10msFitsHalfOf500kbit) {
  const auto b = bp::periodic_busload(2, 2, 0.010, 500e3);  // worst case: both cars motor
  EXPECT_LE(b.total.load, 0.50);
  const auto paper = bp::periodic_busload(2, 1, 0.010, 500e3);
  EXPECT_NEAR(paper.total.load, 11 * 135 / 0.010 / 500e3, 1e-12);
}

// The exact stuffed length of a frame, checked against can-utils' canframelen
// in its exact mode (values from its output for these frames), and within the
// bounds of no stuff bit at all and the worst case.
TEST(Busload, ExactFrameBitsMatchCanframelenExact) {
  struct Case {
    bool extended;
    std::uint32_t id;
    std::vector<std::uint8_t> data;
    unsigned bits;
  };
  const Case cases[] = {
      {true, 0x1e52dff5, {}, 69},
      {false, 0x243, {0xff}, 57},
      {false, 0x3e9, {0, 0, 0}, 78},
      {false, 0x488, {}, 49},
      {false, 0x7df, {}, 51},
      {false, 0x3c9, {0x6f, 0x93, 0xe6, 0xfa, 0xd1, 0x6a, 0xa4, 0xb3}, 115},
      {false, 0x651, {0x98, 0x08, 0x0c, 0xed, 0x0b, 0xdf, 0x7e, 0x2a}, 115},
      {true, 0x10d5beac, {0x3f, 0xaa, 0x7e, 0xa9, 0x4e, 0x31, 0x77, 0x4d}, 136},
  };
  for (const auto& c : cases) {
    bp::Frame f;
    f.extended = c.extended;
    f.id = c.id;
    f.len = static_cast<std::uint8_t>(c.data.size());
    std::copy(c.data.begin(), c.data.end(), f.data.begin());
    EXPECT_EQ(bp::frame_bits(f), c.bits) << std::hex << c.id;
    const unsigned unstuffed = (c.extended ? 67u : 47u) + 8u * f.len;  // SOF to CRC without stuffing, then 13 bits
    EXPECT_GE(bp::frame_bits(f), unstuffed);
    EXPECT_LE(bp::frame_bits(f), bp::worst_case_frame_bits(c.extended, f.len));
  }
}
