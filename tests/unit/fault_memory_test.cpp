#include <gtest/gtest.h>

#include "brake/diagnostics/fault_memory.hpp"

namespace bd = brake::diagnostics;
namespace bp = brake::proto;
namespace sb = bd::status_bit;

namespace {

const std::size_t kCommand = bp::dtc_index(bp::dtc_spec("command_stale"), 0);
const std::size_t kOverrun = bp::dtc_index(bp::dtc_spec("overrun"), 0);

bd::ActiveDtcs only(std::size_t i) {
  bd::ActiveDtcs a;
  a[i] = true;
  return a;
}

bd::Snapshot at_speed(double v) {
  bd::Snapshot s;
  s.speed_mps = v;
  s.bogie_count = 4;
  s.target_pressure_pa[1] = 210e3;
  return s;
}

}  // namespace

TEST(FaultMemory, AnOnsetIsPendingFailedAndCountedWithItsSnapshotAndTime) {
  bd::FaultMemory m;
  m.begin_cycle({});
  EXPECT_FALSE(m.update({}, at_speed(20), {1.0, 1000.0})) << "nothing failed: nothing to keep";
  EXPECT_TRUE(m.update(only(kCommand), at_speed(15), {2.0, 1001.0}));
  const auto& r = m.image().records[kCommand];
  EXPECT_EQ(r.status, sb::test_failed | sb::test_failed_this_cycle | sb::pending | sb::failed_since_clear |
                          sb::warning_indicator);
  EXPECT_EQ(r.occurrences, 1u);
  EXPECT_EQ(r.first, (bd::Occurrence{2.0, 1001.0}));
  EXPECT_EQ(r.snapshot.speed_mps, 15);
  EXPECT_EQ(r.snapshot.target_pressure_pa[1], 210e3);
  EXPECT_EQ(m.image().records[kOverrun].status, 0) << "tested every period, never failed: status 0";
}

TEST(FaultMemory, ConfirmedAfterOneSecondActiveAndHealedKeepsPendingAndHistory) {
  bd::FaultMemory m;
  m.begin_cycle({});
  m.update(only(kOverrun), at_speed(10), {5.0, 0});
  EXPECT_FALSE(m.update(only(kOverrun), at_speed(10), {5.9, 0}));
  EXPECT_FALSE(m.image().records[kOverrun].status & sb::confirmed);
  EXPECT_TRUE(m.update(only(kOverrun), at_speed(10), {6.0, 0}));
  EXPECT_TRUE(m.image().records[kOverrun].status & sb::confirmed);
  EXPECT_FALSE(m.image().records[kOverrun].status & sb::warning_indicator) << "overrun asks for no warning";
  EXPECT_TRUE(m.update({}, at_speed(10), {7.0, 0}));
  const auto status = m.image().records[kOverrun].status;
  EXPECT_FALSE(status & sb::test_failed);
  EXPECT_TRUE(status & sb::pending);
  EXPECT_TRUE(status & sb::confirmed);
  // A second onset counts, keeps the first occurrence and takes the new snapshot.
  m.update(only(kOverrun), at_speed(3), {9.0, 0});
  const auto& r = m.image().records[kOverrun];
  EXPECT_EQ(r.occurrences, 2u);
  EXPECT_EQ(r.first.monotonic_s, 5.0);
  EXPECT_EQ(r.last.monotonic_s, 9.0);
  EXPECT_EQ(r.snapshot.speed_mps, 3);
}

TEST(FaultMemory, ANewCycleKeepsPendingForOneCycleAndConfirmedUntilItAges) {
  bd::FaultMemory m;
  m.begin_cycle({});
  m.update(only(kCommand), at_speed(0), {0, 0});
  m.update(only(kCommand), at_speed(0), {1.5, 0});  // confirmed
  const auto sequence = m.image().sequence;
  m.begin_cycle(m.image());  // the daemon restarts: the last cycle failed
  auto status = m.image().records[kCommand].status;
  EXPECT_EQ(m.image().operation_cycle, 2u);
  EXPECT_GT(m.image().sequence, sequence);
  EXPECT_FALSE(status & (sb::test_failed | sb::test_failed_this_cycle | sb::warning_indicator));
  EXPECT_TRUE(status & sb::pending) << "failed in the last cycle";
  EXPECT_TRUE(status & sb::not_completed_this_cycle);
  m.update({}, at_speed(0), {0, 0});
  EXPECT_FALSE(m.image().records[kCommand].status & sb::not_completed_this_cycle);
  m.begin_cycle(m.image());  // a cycle without failure ended
  EXPECT_FALSE(m.image().records[kCommand].status & sb::pending);
  EXPECT_TRUE(m.image().records[kCommand].status & sb::confirmed);
  for (int c = 0; c < bd::FaultMemory::kAgingCycles; ++c) m.begin_cycle(m.image());
  status = m.image().records[kCommand].status;
  EXPECT_FALSE(status & sb::confirmed) << "aged out after " << bd::FaultMemory::kAgingCycles << " clean cycles";
  EXPECT_TRUE(status & sb::failed_since_clear);
  EXPECT_EQ(m.image().records[kCommand].occurrences, 1u) << "the history stays until cleared";
}

TEST(FaultMemory, ClearForgetsEveryRecordAndMarksThemUntested) {
  bd::FaultMemory m;
  m.begin_cycle({});
  m.update(only(kCommand), at_speed(0), {0, 0});
  m.clear();
  const auto& r = m.image().records[kCommand];
  EXPECT_EQ(r.occurrences, 0u);
  EXPECT_EQ(r.status, sb::not_completed_since_clear | sb::not_completed_this_cycle);
  EXPECT_EQ(m.image().operation_cycle, 1u);
  EXPECT_TRUE(m.update(only(kCommand), at_speed(0), {1, 0})) << "still active: a new onset";
}

TEST(FaultMemory, ActiveCodesComeFromTheFlagsAndFromEachSenderOfTheTrain) {
  brake::control::TrainConfig train;
  train.car_count = 2;
  train.cars[0].motor = true;
  brake::control::Inputs in;
  for (std::size_t b = 0; b < 4; ++b) in.bogies[b].speed_valid = in.bogies[b].pressure_valid = in.bogies[b].load_valid = true;
  in.bogies[3].pressure_valid = false;
  in.ed[0].valid = false;  // the motor car's TCU is silent; car 2 has none
  brake::control::Status status;
  status.failed_bogies = 1u << 1;
  const auto a = bd::active_dtcs(bp::fault_overrun | bp::fault_bogie_fault, false, in, status, train);
  EXPECT_TRUE(a[kOverrun]);
  EXPECT_TRUE(a[bp::dtc_index(bp::dtc_spec("bogie_fault"), 0)]);
  EXPECT_FALSE(a[kCommand]);
  EXPECT_TRUE(a[bp::dtc_index(bp::dtc_spec("bogie_feedback_missing"), 3)]);
  EXPECT_FALSE(a[bp::dtc_index(bp::dtc_spec("bogie_feedback_missing"), 2)]);
  EXPECT_FALSE(a[bp::dtc_index(bp::dtc_spec("bogie_feedback_missing"), 4)]) << "no car 3 in this train";
  EXPECT_TRUE(a[bp::dtc_index(bp::dtc_spec("bogie_not_following"), 1)]);
  EXPECT_TRUE(a[bp::dtc_index(bp::dtc_spec("ed_feedback_missing"), 0)]);
  EXPECT_FALSE(a[bp::dtc_index(bp::dtc_spec("ed_feedback_missing"), 1)]) << "a trailer has no ED";
  EXPECT_EQ(a.count(), 5u);
  // A foreign master is a train-level code of its own (it has no GatewayHealth bit).
  const auto foreign = bd::active_dtcs(0, true, in, status, train);
  EXPECT_TRUE(foreign[bp::dtc_index(bp::dtc_spec("foreign_master"), 0)]);
  EXPECT_EQ(foreign.count(), 4u) << "and the per-sender ones as before";
  EXPECT_TRUE(bp::kDtcSpecs[bp::dtc_spec("foreign_master")].warning);
}
