#include <gtest/gtest.h>

#include "brake/proto/e2e.hpp"

namespace bp = brake::proto;
using V = bp::CounterVerdict;

TEST(CounterChecker, FirstFrameIsInitialThenIncrementsAreOk) {
  bp::CounterChecker c;
  EXPECT_EQ(c.check(7), V::initial);
  EXPECT_EQ(c.check(8), V::ok);
  EXPECT_EQ(c.check(9), V::ok);
}

TEST(CounterChecker, RepeatedCounterIsRejected) {
  bp::CounterChecker c;
  c.check(4);
  EXPECT_EQ(c.check(4), V::repeated);
  EXPECT_EQ(c.check(4), V::repeated);  // a stuck sender stays rejected
  EXPECT_EQ(c.check(5), V::ok);
}

TEST(CounterChecker, SkippedCounterIsRejectedAndResynchronises) {
  bp::CounterChecker c;
  c.check(1);
  EXPECT_EQ(c.check(3), V::skipped);
  EXPECT_EQ(c.check(4), V::ok);  // one lost frame costs exactly one more
}

TEST(CounterChecker, WrapFrom15To0IsOk) {
  bp::CounterChecker c;
  c.check(14);
  EXPECT_EQ(c.check(15), V::ok);
  EXPECT_EQ(c.check(0), V::ok);
  EXPECT_EQ(c.check(1), V::ok);
}

TEST(CounterChecker, WrapThatSkipsIsSkipped) {
  bp::CounterChecker c;
  c.check(15);
  EXPECT_EQ(c.check(1), V::skipped);
}

TEST(CounterChecker, MaxDeltaToleratesLostFrames) {
  bp::CounterChecker c(2);
  c.check(15);
  EXPECT_EQ(c.check(1), V::ok);
  EXPECT_EQ(c.check(4), V::skipped);
}

TEST(CounterChecker, ResetAcceptsAnyCounterAsInitial) {
  bp::CounterChecker c;
  c.check(3);
  c.reset();
  EXPECT_EQ(c.check(3), V::initial);
}
