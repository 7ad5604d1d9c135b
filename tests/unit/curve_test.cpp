#include <gtest/gtest.h>

#include "brake/control/train_config.hpp"

namespace bc = brake::control;

TEST(Table1, FullServiceCurveHasThePapersValues) {
  const auto c = bc::table1_full_service();
  auto at_kmh = [&](double v) { return c(v / 3.6); };
  EXPECT_NEAR(at_kmh(0), 0.9391, 1e-9);
  EXPECT_NEAR(at_kmh(3), 0.9391, 1e-4);
  EXPECT_NEAR(at_kmh(12), 0.015727 * 12 + 0.8605, 1e-9);
  EXPECT_NEAR(at_kmh(50), 1.175, 1e-3);
  EXPECT_NEAR(at_kmh(100), 1.5217 - 0.004333 * 100, 1e-9);
  EXPECT_NEAR(at_kmh(140), 1.5217 - 0.004333 * 140, 1e-9);
  EXPECT_NEAR(at_kmh(160), at_kmh(140), 1e-12);  // held outside the table
}

TEST(Curve, RejectsNonIncreasingPointsAndTooManyPoints) {
  bc::Curve c;
  const bc::Curve::Point bad[] = {{0, 1}, {0, 2}};
  EXPECT_FALSE(c.assign(bad));
  std::array<bc::Curve::Point, bc::Curve::kMaxPoints + 1> many{};
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = {static_cast<double>(i), 0};
  EXPECT_FALSE(c.assign(many));
}

TEST(Curve, InterpolatesEachSegmentOnItsOwnSlopeAndARejectedTableChangesNothing) {
  bc::Curve c{{0, 0}, {10, 100}, {20, 50}};
  EXPECT_DOUBLE_EQ(c(5), 50);
  EXPECT_DOUBLE_EQ(c(15), 75);
  EXPECT_DOUBLE_EQ(c(-1), 0);
  EXPECT_DOUBLE_EQ(c(30), 50);
  const bc::Curve::Point bad[] = {{0, 1}, {0, 2}};
  EXPECT_FALSE(c.assign(bad));
  EXPECT_DOUBLE_EQ(c(15), 75);
  const bc::Curve::Point fewer[] = {{0, 10}, {4, 30}};
  ASSERT_TRUE(c.assign(fewer));
  EXPECT_DOUBLE_EQ(c(1), 15);
  EXPECT_DOUBLE_EQ(c(10), 30);
}

TEST(Config, PaperTrainIsValidAndBadValuesAreNamed) {
  auto config = bc::paper_test_train();
  EXPECT_TRUE(bc::validate(config).empty());
  config.control.dead_zone_mps2 = -1;
  config.train.brake.efficiency = 1.5;
  const auto errors = bc::validate(config);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].rfind("brake.efficiency", 0), 0u);
  EXPECT_EQ(errors[1].rfind("control.dead_zone_mps2", 0), 0u);
}
