// Faults injected into a running brake-gatewayd + brake-plant on vcan (run
// through tests/vm/run-in-vm). For each: the outputs stay within limits, the
// fault is counted and reported, and control resumes when it ends.
#include "system_fixture.hpp"

namespace bp = brake::proto;
using namespace brake::test;
using namespace std::chrono_literals;

namespace {

constexpr double kMaxPressurePa = 600e3;  // limits.max_cylinder_pressure_kpa of the shipped configuration

std::vector<bp::Decoded> decoded(const std::vector<Seen>& frames, std::uint32_t id, std::size_t from = 0) {
  std::vector<bp::Decoded> out;
  for (std::size_t i = from; i < frames.size(); ++i)
    if (frames[i].frame.id == id)
      if (const auto d = decode(frames[i].frame)) out.push_back(*d);
  return out;
}

double health(const bp::Decoded& d, bp::gateway_health::Signal s) { return d.values[s]; }
bool flag(const bp::Decoded& health_frame, bp::FaultBit bit) {
  return static_cast<unsigned>(health_frame.values[bp::gateway_health::fault_flags]) & bit;
}

// Every target the gateway sent is within the physical limits and decodes.
// Frames in [skip_from, skip_to) are left out: a flood forges our IDs too.
void expect_outputs_within_limits(const std::vector<Seen>& frames, std::size_t skip_from, std::size_t skip_to) {
  std::size_t targets = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& s = frames[i];
    if ((s.frame.id & 0x700) != 0x400 || (i >= skip_from && i < skip_to)) continue;
    const auto d = decode(s.frame);
    ASSERT_TRUE(d) << "an output frame does not decode";
    for (auto p : {bp::car_target::bogie1_target_pressure, bp::car_target::bogie2_target_pressure}) {
      EXPECT_GE(d->values[p], 0);
      EXPECT_LE(d->values[p], kMaxPressurePa);
    }
    EXPECT_GE(d->values[bp::car_target::ed_force_request], 0);
    ++targets;
  }
  EXPECT_GT(targets, 100u);
}

// Control had resumed before the train stopped: the last status frames while
// the train still reported say decel mode, not degraded.
void expect_control_resumed(const std::vector<Seen>& frames) {
  std::size_t end = frames.size();
  while (end > 0 && !from_train(frames[end - 1].frame)) --end;
  std::vector<bp::Decoded> status;
  for (std::size_t i = 0; i < end; ++i)
    if (frames[i].frame.id == 0x500)
      if (const auto d = decode(frames[i].frame)) status.push_back(*d);
  ASSERT_GT(status.size(), 10u);
  // The very last periods see the train at standstill, where it stops reporting: skip them.
  for (std::size_t i = status.size() - 10; i < status.size() - 5; ++i) {
    EXPECT_EQ(status[i].values[bp::gateway_status::mode], static_cast<double>(bp::GatewayMode::decel));
    EXPECT_EQ(status[i].values[bp::gateway_status::degraded], 0);
  }
}

void cansend(const bp::Frame& f) { run("cansend " + std::string(kIface) + " " + bp::format_cansend(f)); }

class FaultInjection : public System {
 protected:
  // Daemon and plant braking from 60 km/h; returns once the brake is on.
  void start(const std::string& name) {
    auto [gw, train] = start_braking(name, 3s);
    gw_.emplace(std::move(gw));
    train_.emplace(std::move(train));
  }
  // The plant stops the train; the daemon is stopped; every output was within limits.
  void finish(std::size_t skip_from = 0, std::size_t skip_to = 0) {
    ASSERT_EQ(train_->wait(), 0) << train_->err();
    EXPECT_TRUE(last_json_line(train_->out())["stopped"].get<bool>());
    frames_ = bus_.frames();
    expect_outputs_within_limits(frames_, skip_from, skip_to);
    expect_control_resumed(frames_);
    EXPECT_EQ(gw_->stop(), 0) << gw_->err();
  }
  BusRecorder bus_;
  std::optional<Process> gw_, train_;
  std::vector<Seen> frames_;
};

}  // namespace

TEST_F(FaultInjection, ARandomFloodAtFullRateKeepsThePeriodAndTheRealSendersCount) {
  start("flood");
  const auto before = bus_.size();
  // Random IDs, lengths and data as fast as the bus takes them, for 2 s.
  Process flood({"timeout", "2", "cangen", kIface, "-g", "0", "-p", "5", "-I", "r", "-L", "r", "-D", "r"},
                tmp("cangen"));
  flood.wait(10s);
  // The recorder lags on a busy guest: the flood ends where it has read past
  // the moment cangen exited, or a forged frame of ours read later counts as the gateway's.
  const double flood_ended_s = bus_time_now_s();
  ASSERT_TRUE(wait_for(bus_, [&](const std::vector<Seen>& f) { return !f.empty() && f.back().time_s > flood_ended_s; },
                       5s));
  const auto after = bus_.size();
  finish(before, after);
  std::size_t foreign = 0;
  for (std::size_t i = before; i < after; ++i) foreign += !bp::find_address(frames_[i].frame.id, false);
  std::cout << "flood: " << (after - before) << " frames on the bus in 2 s, " << foreign << " with IDs not ours\n";
  EXPECT_GT(after - before, 2000u) << "the flood did not flood";
  const auto h = decoded(frames_, 0x501, before);
  const auto s = decoded(frames_, 0x500, before);
  ASSERT_FALSE(h.empty());
  EXPECT_GT(exit_count(gw_->err(), "rejected frames"), 0u) << "random frames in our families are rejected\n" << gw_->err();
  // The loop kept its period: the gateway's status frames kept coming at 10 ms.
  std::size_t status_in_flood = 0;
  for (std::size_t i = before; i < after; ++i) status_in_flood += frames_[i].frame.id == 0x500;
  EXPECT_GE(status_in_flood, 150u) << "2 s at 10 ms is 200 periods";
  // Real feedback was still accepted: the gateway stayed out of degraded mode for most of the flood.
  std::size_t degraded = 0, seen = 0;
  for (std::size_t i = before; i < after; ++i) {
    if (frames_[i].frame.id != 0x500) continue;
    ++seen;
    degraded += decode(frames_[i].frame)->values[bp::gateway_status::degraded] == 1;
  }
  EXPECT_LT(degraded, seen / 10 + 1) << degraded << " of " << seen << " periods degraded during the flood";
}

TEST_F(FaultInjection, WrongLengthBadCrcRepeatedAndSkippedCountersAreRejectedAndCounted) {
  start("e2e");
  // The newest frame of bogie unit C1B1, replayed (repeated counter), with its
  // counter advanced by 3 (skipped), truncated (length) and corrupted (CRC).
  bp::Frame last{};
  for (const auto& s : bus_.frames())
    if (s.frame.id == 0x200) last = s.frame;
  ASSERT_EQ(last.id, 0x200u);
  const auto rejected_before = health(decoded(bus_.frames(), 0x501).back(), bp::gateway_health::rejected_frames);
  auto skipped = last;
  bp::set_bits(skipped.data, 8, 4, (bp::get_bits(skipped.data, 8, 4) + 3) % 16);
  skipped.data[0] = bp::e2e_crc(skipped.id, skipped.data);
  auto short_frame = last;
  short_frame.len = 5;
  auto bad_crc = last;
  bad_crc.data[0] ^= 0xFF;
  for (const auto& f : {last, skipped, short_frame, bad_crc}) {
    cansend(f);
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(200ms);
  const auto rejected_after = health(decoded(bus_.frames(), 0x501).back(), bp::gateway_health::rejected_frames);
  // At least the four injected; a skip also costs the genuine frame after it.
  EXPECT_GE(rejected_after - rejected_before, 4);
  EXPECT_LE(rejected_after - rejected_before, 8);
  finish();
  // The last report of rejections names every reason injected.
  const auto log = gw_->err();
  const auto report = log.rfind("rejected input frames");
  ASSERT_NE(report, std::string::npos) << log;
  const auto line = log.substr(report, log.find('\n', report) - report);
  for (const char* none : {"length 0,", "crc 0,", "counter 0,"}) EXPECT_EQ(line.find(none), std::string::npos) << line;
}

TEST_F(FaultInjection, ErrorFramesAndBusOffAreCountedReportedAndClearedOnRestart) {
  start("bus-off");
  const auto from = bus_.size();
  run(std::string("cansend ") + kIface + " 20000004#0004000000000000");  // controller problem: rx warning
  run(std::string("cansend ") + kIface + " 20000040#0000000000000000");  // bus-off
  std::this_thread::sleep_for(300ms);
  auto h = decoded(bus_.frames(), 0x501, from);
  ASSERT_FALSE(h.empty());
  EXPECT_TRUE(flag(h.back(), bp::fault_bus_off));
  EXPECT_TRUE(flag(h.back(), bp::fault_bus_error));
  EXPECT_GE(health(h.back(), bp::gateway_health::bus_errors), 2);
  run(std::string("cansend ") + kIface + " 20000100#0000000000000000");  // controller restarted
  std::this_thread::sleep_for(300ms);
  h = decoded(bus_.frames(), 0x501, from);
  EXPECT_FALSE(flag(h.back(), bp::fault_bus_off));
  finish();
  EXPECT_NE(gw_->err().find("bus-off"), std::string::npos) << gw_->err();
}

TEST_F(FaultInjection, TheInterfaceDownAndUpThreeTimesIsSurvivedInProcess) {
  start("ifdown");
  for (int i = 0; i < 3; ++i) {
    run(std::string("ip link set ") + kIface + " down");
    std::this_thread::sleep_for(300ms);
    run(std::string("ip link set ") + kIface + " up");
    std::this_thread::sleep_for(700ms);
  }
  finish();
  const auto h = decoded(frames_, 0x501);
  EXPECT_EQ(health(h.back(), bp::gateway_health::restarts), 3);
  EXPECT_FALSE(flag(h.back(), bp::fault_interface_down));
  // While the interface is down the daemon tries to reopen every 100 ms, and
  // neither those tries nor the reopenings allocate (71 allocations here
  // before the socket's filters and the channel's socket left the heap, then
  // one per reopening until the socket's wait got memory of its own).
  EXPECT_EQ(exit_count(gw_->err(), "socket reopenings"), 3u);
  ASSERT_NE(gw_->err().find("heap allocations in the running loop:"), std::string::npos) << gw_->err();
  EXPECT_EQ(exit_count(gw_->err(), "heap allocations in the running loop:"), 0u) << gw_->err();
}

TEST_F(FaultInjection, AFrozenPlantIsReportedStaleAndControlResumesWhenItThaws) {
  start("frozen");
  const auto from = bus_.size();
  train_->signal(SIGSTOP);
  std::this_thread::sleep_for(1s);
  train_->signal(SIGCONT);
  std::this_thread::sleep_for(200ms);
  const auto h = decoded(bus_.frames(), 0x501, from);
  bool stale = false;
  for (const auto& d : h) stale = stale || (flag(d, bp::fault_speed_stale) && flag(d, bp::fault_command_stale));
  EXPECT_TRUE(stale) << "1 s without the train: feedback and command stale";
  finish();
}

TEST_F(FaultInjection, TheDaemonKilledAndRestartedMidBrakeTakesOverFromTheBackup) {
  start("restart");
  gw_->signal(SIGKILL);
  gw_->wait(2s);
  std::this_thread::sleep_for(500ms);
  const auto restarted_from = bus_.size();
  gw_.emplace(gatewayd("decel", "gatewayd-restarted"));
  finish();
  EXPECT_NE(train_->err().find("local backup"), std::string::npos) << train_->err();
  // The new instance's targets reached the bogie units: their backup flag cleared.
  const auto feedback = decoded(frames_, 0x200, restarted_from);
  ASSERT_FALSE(feedback.empty());
  EXPECT_EQ(feedback.back().values[bp::bogie_feedback::backup_active], 0);
}
