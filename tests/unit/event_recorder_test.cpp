#include <gtest/gtest.h>

#include <vector>

#include "brake/diagnostics/event_recorder.hpp"

namespace bd = brake::diagnostics;

namespace {

bd::RecordedFrame at(double t) {
  bd::RecordedFrame f;
  f.time_s = t;
  f.frame.id = static_cast<std::uint32_t>(t * 10) & 0x7FF;
  return f;
}

std::vector<double> taken(bd::EventRecorder& r) {
  std::vector<double> times;
  r.take([&](const bd::RecordedFrame& f) { times.push_back(f.time_s); });
  return times;
}

}  // namespace

TEST(EventRecorder, ARecordingHoldsTheSecondsBeforeAndAfterItsTriggerOldestFirst) {
  bd::EventRecorder r(1000, 2.0, 1.0);
  for (int k = 0; k < 50; ++k) r.add(at(0.1 * k));  // 0.0 .. 4.9 s
  ASSERT_TRUE(r.trigger(bd::RecordingTrigger::emergency, 4.0));
  EXPECT_FALSE(r.complete(4.9));
  EXPECT_FALSE(r.trigger(bd::RecordingTrigger::dtc_onset, 4.5)) << "inside the recording under way";
  for (int k = 50; k < 60; ++k) r.add(at(0.1 * k));  // to 5.9 s
  EXPECT_TRUE(r.complete(5.01));
  EXPECT_EQ(r.window()->why, bd::RecordingTrigger::emergency);
  const auto times = taken(r);
  ASSERT_FALSE(times.empty());
  EXPECT_NEAR(times.front(), 2.0, 1e-9);
  EXPECT_NEAR(times.back(), 5.0, 1e-9);
  EXPECT_EQ(times.size(), 31u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_FALSE(r.window()) << "closed: the next trigger starts a new one";
  EXPECT_TRUE(r.trigger(bd::RecordingTrigger::dtc_onset, 6.0));
}

TEST(EventRecorder, TheRingKeepsTheNewestFramesWhenItWraps) {
  bd::EventRecorder r(8, 100.0, 1.0);
  for (int k = 0; k < 20; ++k) r.add(at(k));
  EXPECT_EQ(r.size(), 8u);
  r.trigger(bd::RecordingTrigger::decel_shortfall, 19.0);
  const auto times = taken(r);
  EXPECT_EQ(times, (std::vector<double>{12, 13, 14, 15, 16, 17, 18, 19}));
}
