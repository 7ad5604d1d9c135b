#include <gtest/gtest.h>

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
  EXPECT_EQ(b.from_gateway.frames_per_period, 8u + 2u);
  EXPECT_NEAR(b.total.load, 35 * 135 / 0.010 / 1e6, 1e-12);
  EXPECT_LE(b.total.load, 0.50);
}

TEST(Busload, PaperTrainAt10msFitsHalfOf500kbit) {
  const auto b = bp::periodic_busload(2, 2, 0.010, 500e3);  // worst case: both cars motor
  EXPECT_LE(b.total.load, 0.50);
  const auto paper = bp::periodic_busload(2, 1, 0.010, 500e3);
  EXPECT_NEAR(paper.total.load, 10 * 135 / 0.010 / 500e3, 1e-12);
}
