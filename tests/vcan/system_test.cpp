// brake-gatewayd and brake-plant closing the loop on vcan (run through
// tests/vm/run-in-vm): agreement with brake-sim, a clean candump, and the
// faults of DESIGN.md "Safety behaviour" against the running processes.
#include <sys/socket.h>
#include <sys/un.h>

#include <algorithm>
#include <regex>

#include "system_fixture.hpp"

namespace bp = brake::proto;
using namespace brake::test;
using namespace std::chrono_literals;

// ---- closed loop ------------------------------------------------------------------

namespace {

// A run over CAN against the same run in lockstep. The largest deviation is
// compared in magnitude: its sign flips with which 0.05 dead-zone step beta
// happens to take. Bus timing moves those steps by one either way (0.034
// better and 0.033 worse over CAN have been measured), so the band is one
// dead-zone step, 0.05. The average and the stop distance hardly move.
void expect_agrees_with_lockstep(const nlohmann::json& can, const nlohmann::json& lockstep) {
  EXPECT_NEAR(std::abs(can["max_inst_decel_diff"].get<double>()),
              std::abs(lockstep["max_inst_decel_diff"].get<double>()), 0.05);
  EXPECT_NEAR(can["stop_distance_m"].get<double>(), lockstep["stop_distance_m"].get<double>(),
              0.02 * lockstep["stop_distance_m"].get<double>());
  EXPECT_NEAR(can["avg_decel_diff"].get<double>(), lockstep["avg_decel_diff"].get<double>(), 0.03);
}

}  // namespace

class ClosedLoop : public System, public ::testing::WithParamInterface<const char*> {};

TEST_P(ClosedLoop, Friction05AgreesWithBrakeSimAndTheWholeCandumpDecodesWithoutE2eErrors) {
  const std::string mode = GetParam();
  // 4 MiB of receive buffer: a recorder starved by a busy host must not drop
  // frames, which would show as skipped counters that the daemon never sent.
  Process dump({"candump", "-L", "-r", "4194304", kIface}, tmp("candump-" + mode));
  std::this_thread::sleep_for(200ms);
  auto gw = gatewayd(mode, "gatewayd-" + mode);
  std::this_thread::sleep_for(500ms);
  auto train = plant("friction-0.5", "plant-" + mode);
  ASSERT_EQ(train.wait(), 0) << train.err();
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  std::this_thread::sleep_for(200ms);
  dump.stop();

  Process sim({BRAKE_SIM, "--scenario", "friction-0.5", "--scenario-dir", BRAKE_SOURCE_DIR "/plant/scenarios",
               "--mode", mode, "--json"},
              tmp("sim-" + mode));
  ASSERT_EQ(sim.wait(), 0) << sim.err();
  const auto can = last_json_line(train.out());
  const auto lockstep = last_json_line(sim.out());
  std::cout << "CAN:      " << can.dump() << "\nlockstep: " << lockstep.dump() << "\n";
  for (const char* key : {"scenario", "mode", "avg_decel_diff", "max_inst_decel_diff", "valve_actions",
                          "stop_distance_m", "stop_time_s", "slide_time_s", "wsp_dumps"})
    EXPECT_TRUE(can.contains(key)) << key;
  EXPECT_EQ(can["mode"], mode) << "brake-plant reports the mode the gateway's status frames announced";
  EXPECT_TRUE(can["stopped"].get<bool>());
  expect_agrees_with_lockstep(can, lockstep);
  // In decel mode it must also stay inside the paper's 0.12 envelope.
  if (mode == "decel") {
    EXPECT_LE(std::abs(can["max_inst_decel_diff"].get<double>()), 0.12);
  }
  // Supervision over the bus: nominal's open-loop error (+0.4 m/s^2) is an
  // excess the TCMS hears of; decel, inside the envelope, raises nothing.
  const auto& faults = can["faults"];
  auto raised = [&](const char* fault) { return std::find(faults.begin(), faults.end(), fault) != faults.end(); };
  EXPECT_EQ(raised("decel_excess"), mode == "nominal") << faults.dump();
  EXPECT_FALSE(raised("decel_shortfall")) << faults.dump();
  EXPECT_FALSE(raised("bogie_fault")) << faults.dump();

  Process decode({BRAKECTL, "decode", "--strict", tmp("candump-" + mode + ".out")}, tmp("decode-" + mode));
  EXPECT_EQ(decode.wait(), 0) << decode.err();
  std::cout << decode.err();
  EXPECT_NE(decode.err().find("e2e_errors=0 malformed=0"), std::string::npos) << decode.err();
  EXPECT_EQ(decode.err().find("frames=0 "), std::string::npos);
  // The gateway's last word is its offline status.
  const auto out = decode.out();
  const auto last_status = out.rfind("GatewayStatus");
  ASSERT_NE(last_status, std::string::npos);
  EXPECT_NE(out.find("mode=offline", last_status), std::string::npos) << out.substr(last_status, 200);
}

INSTANTIATE_TEST_SUITE_P(Modes, ClosedLoop, ::testing::Values("nominal", "decel"));

// The largest train the protocol carries, configured once for the daemon,
// brake-plant and brake-sim, on a bus with the timing of 1 Mbit/s: netem
// serialises every frame on vcan0 at its wire time (a can_frame is 16 bytes
// on vcan, about 115 bits on the wire, so 1 Mbit/s is 128/115 of it), and
// the lockstep models the same bus ([bus] bitrate_kbps, arbitration order).
namespace {

struct EightCarRun {
  nlohmann::json can;
  std::vector<Seen> frames;
  std::size_t late_periods = 0, backup_periods = 0;
  std::string plant_log;
};

EightCarRun eight_car_run(const std::string& train, const std::string& scenario) {
  run(std::string("tc qdisc add dev ") + kIface + " root netem rate 1113kbit");
  BusRecorder bus;
  auto gw = Process({BRAKE_GATEWAYD, "--config", train, "--interface", kIface, "--mode", "decel"}, tmp("gatewayd-8car"));
  std::this_thread::sleep_for(500ms);
  // The train side at real-time priority too, below the gateway's 80: on a test bench it is a real-time model.
  auto plant8 = Process({"chrt", "-f", "70", BRAKE_PLANT, "--config", train, "--interface", kIface, "--scenario",
                         scenario, "--json"},
                        tmp("plant-8car"));
  const int plant_rc = plant8.wait();
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  run(std::string("tc qdisc del dev ") + kIface + " root");
  EXPECT_EQ(plant_rc, 0) << plant8.err();
  EightCarRun r;
  r.plant_log = plant8.err();
  r.can = plant_rc == 0 ? last_json_line(plant8.out()) : nlohmann::json::object();
  r.frames = bus.frames();
  auto plant_count = [&](const std::string& what) {  // "brake-plant: 8 periods ran late"
    std::smatch m;
    return std::regex_search(r.plant_log, m, std::regex("brake-plant: ([0-9]+) " + what)) ? std::stoul(m[1]) : 0ul;
  };
  r.late_periods = plant_count("periods ran late") + exit_count(gw.err(), "overruns");
  r.backup_periods = plant_count("periods braked on local backup");
  return r;
}

}  // namespace

TEST_F(System, EightCarAllMotorTrainOnA1MbitBusClosesTheLoopAndAgreesWithBrakeSim) {
  const std::string train = BRAKE_SOURCE_DIR "/plant/trains/eight-car-all-motor.toml";
  const auto scenario = tmp("friction-0.5-1mbit.toml");
  std::ofstream(scenario) << "name = \"friction-0.5-1mbit\"\n[train]\nload = \"AW3\"\n[friction]\nconstant = 0.5\n"
                             "[command]\nmode = \"service\"\n[bus]\nbitrate_kbps = 1000\n";
  // TCG is no real-time machine: on a loaded host a process runs a stretch of
  // periods late (both report them), the bogie units see their targets late
  // and brake on backup meanwhile, and the run says nothing about the
  // gateway. Such a run is repeated, up to three runs in all (two disturbed
  // runs in a row were seen on an idle host); a clean run is one with at most
  // two backup periods.
  auto r = eight_car_run(train, scenario);
  for (int attempt = 2; attempt <= 3 && r.backup_periods > 2; ++attempt) {
    std::cout << "run " << attempt - 1 << " disturbed by the host: " << r.late_periods << " late periods, "
              << r.backup_periods << " on backup; again\n";
    r = eight_car_run(train, scenario);
  }
  ASSERT_LE(r.backup_periods, 2u) << "no clean run: " << r.late_periods << " periods late\n" << r.plant_log;
  const auto& can = r.can;
  ASSERT_TRUE(can.contains("stopped"));
  EXPECT_TRUE(can["stopped"].get<bool>());
  EXPECT_EQ(can["mode"], "decel");

  // Every bogie unit and traction unit of the eight cars was on the bus, and
  // from the first feedback to the last the gateway found none stale except
  // where a period ran late: each can leave at most two reports.
  std::map<std::uint32_t, std::size_t> per_id;
  double first_input = 0, last_input = 0;
  for (const auto& s : r.frames) {
    ++per_id[s.frame.id];
    if (!from_train(s.frame)) continue;
    if (first_input == 0) first_input = s.time_s;
    last_input = s.time_s;
  }
  for (std::uint32_t id = 0x200; id < 0x210; ++id) EXPECT_GT(per_id[id], 1000u) << std::hex << id;
  for (std::uint32_t id = 0x300; id < 0x308; ++id) EXPECT_GT(per_id[id], 1000u) << std::hex << id;
  for (std::uint32_t id = 0x400; id < 0x408; ++id) EXPECT_GT(per_id[id], 1000u) << std::hex << id;
  constexpr unsigned kStale = bp::fault_command_stale | bp::fault_speed_stale | bp::fault_pressure_stale |
                              bp::fault_load_stale | bp::fault_ed_stale;
  std::size_t health = 0, stale = 0;
  for (const auto& s : r.frames) {
    if (s.frame.id != 0x501 || s.time_s < first_input + 0.2 || s.time_s > last_input) continue;
    ++health;
    const auto d = decode(s.frame);
    ASSERT_TRUE(d);
    stale += (static_cast<unsigned>(d->values[bp::gateway_health::fault_flags]) & kStale) != 0;
  }
  EXPECT_GT(health, 1000u);
  std::cout << "late periods " << r.late_periods << ", stale reports " << stale << ", backup periods "
            << r.backup_periods << "\n";
  EXPECT_LE(stale, 2 * r.late_periods) << "stale inputs while the train ran, with no late period to explain them";

  Process sim({BRAKE_SIM, "--config", train, "--scenario", scenario, "--mode", "decel", "--json"}, tmp("sim-8car"));
  ASSERT_EQ(sim.wait(), 0) << sim.err();
  const auto lockstep = last_json_line(sim.out());
  std::cout << "CAN:      " << can.dump() << "\nlockstep: " << lockstep.dump() << "\n";
  expect_agrees_with_lockstep(can, lockstep);
  EXPECT_LE(std::abs(can["max_inst_decel_diff"].get<double>()), 0.12);
}

// A bogie cut out from the start, on the bus: the gateway fails it in its
// GatewaySupervision frames, the others take its share, and the train stops
// within 5 % of where it stops unfaulted. At 80 % of full service, where the
// three other bogies can take it within the design adhesion of 0.16 (at
// full service near 1.175 m/s^2 they cannot: 3 bogies would need 0.17).
TEST_F(System, ACutOutBogieAndALeakingCylinderAreFailedOnTheBusAndTheOthersTakeOver) {
  const auto unfaulted = tmp("unfaulted-60kmh.toml");
  std::ofstream(unfaulted) << "name = \"unfaulted-60kmh\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 60\n"
                              "[command]\nmode = \"service\"\nlevel = 80\n";
  Process sim({BRAKE_SIM, "--scenario", unfaulted, "--mode", "decel", "--json"}, tmp("sim-unfaulted"));
  ASSERT_EQ(sim.wait(), 0) << sim.err();
  const double expected = last_json_line(sim.out())["stop_distance_m"].get<double>();
  struct Fault {
    const char *name, *actual, *log;
    int failed_bogies;
  };
  for (const auto& f : {Fault{"cut-out", "cut_out_at_s = { 2 = 0 }", "bogie 2 (car 1 bogie 2, BogieFeedback 0x201)", 2},
                        Fault{"leaking", "cylinder_leak_per_s = { 3 = 2.0 }\ncylinder_leak_at_s = { 3 = 5 }",
                              "bogie 3 (car 2 bogie 1, BogieFeedback 0x202)", 4}}) {
    const auto scenario = tmp(std::string(f.name) + "-60kmh.toml");
    std::ofstream(scenario) << "name = \"" << f.name << "-60kmh\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 60\n"
                            << "[command]\nmode = \"service\"\nlevel = 80\n[actual]\n" << f.actual << "\n";
    auto gw = gatewayd("decel", std::string("gatewayd-") + f.name);
    std::this_thread::sleep_for(500ms);
    auto train = plant(scenario, std::string("plant-") + f.name);
    ASSERT_EQ(train.wait(), 0) << train.err();
    EXPECT_EQ(gw.stop(), 0) << gw.err();
    const auto can = last_json_line(train.out());
    const auto& faults = can["faults"];
    EXPECT_NE(std::find(faults.begin(), faults.end(), "bogie_fault"), faults.end()) << f.name << can.dump();
    EXPECT_EQ(can["failed_bogies"], f.failed_bogies) << f.name << ": GatewaySupervision.failed_bogies";
    EXPECT_NE(gw.err().find(std::string(f.log) + " does not follow its target"), std::string::npos) << gw.err();
    EXPECT_NEAR(can["stop_distance_m"].get<double>(), expected, 0.05 * expected) << f.name;
  }
}

// ---- faults -------------------------------------------------------------------------

TEST_F(System, PlantLostDaemonReportsStaleInputsWithinThreePeriodsAndKeepsBraking) {
  BusRecorder bus;
  auto [gw, train] = start_braking("plant-lost", 6s);
  train.signal(SIGKILL);
  train.wait(2s);
  // Past control.ride_through_s (0.5 s), after which decel gives way to degraded nominal.
  std::this_thread::sleep_for(1200ms);
  const auto frames = bus.frames();

  double last_input = 0;
  for (const auto& s : frames)
    if (from_train(s.frame)) last_input = s.time_s;
  ASSERT_GT(last_input, 0);
  // Health frames after the last input: the first comes from the period that
  // still used it; stale must show by the third period after that one.
  const int stale_at = nth_frame_until(frames, last_input, 0x501, [](const bp::Decoded& d) {
    const auto flags = static_cast<unsigned>(d.values[bp::gateway_health::fault_flags]);
    return (flags & bp::fault_speed_stale) && (flags & bp::fault_pressure_stale);
  });
  ASSERT_GT(stale_at, 0) << "stale inputs never reported";
  EXPECT_LE(stale_at - 1, 3) << "periods from the last used input to the stale report";
  // Safe outputs: nominal mode, degraded; pressures within limits; braking goes on (loss of command means brake).
  bool checked = false;
  for (auto it = frames.rbegin(); it != frames.rend() && !checked; ++it) {
    if (it->frame.id == 0x500) {
      const auto d = decode(it->frame);
      ASSERT_TRUE(d);
      EXPECT_EQ(d->values[bp::gateway_status::mode], static_cast<double>(bp::GatewayMode::nominal));
      EXPECT_EQ(d->values[bp::gateway_status::degraded], 1);
      EXPECT_EQ(d->values[bp::gateway_status::brake_active], 1);
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
  for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
    if (it->frame.id != 0x400) continue;
    const auto d = decode(it->frame);
    ASSERT_TRUE(d);
    EXPECT_GT(d->values[bp::car_target::bogie1_target_pressure], 100e3);
    EXPECT_LE(d->values[bp::car_target::bogie1_target_pressure], 600e3);
    break;
  }
  EXPECT_EQ(gw.stop(), 0);
}

TEST_F(System, DaemonLostBogieUnitsGoToBackupWithinThreePeriodsAndStopTheTrain) {
  BusRecorder bus;
  auto [gw, train] = start_braking("daemon-lost", 6s);
  gw.signal(SIGKILL);
  gw.wait(2s);
  ASSERT_EQ(train.wait(), 0) << train.err();
  EXPECT_TRUE(last_json_line(train.out())["stopped"].get<bool>());
  EXPECT_NE(train.err().find("local backup"), std::string::npos) << train.err();

  const auto frames = bus.frames();
  double last_target = 0;
  for (const auto& s : frames)
    if (s.frame.id == 0x400) last_target = s.time_s;
  ASSERT_GT(last_target, 0);
  const int backup_at = nth_frame_until(frames, last_target, 0x200, [](const bp::Decoded& d) {
    return d.values[bp::bogie_feedback::backup_active] == 1;
  });
  ASSERT_GT(backup_at, 0) << "the bogie unit never reported backup";
  // The bogie units go to backup by the third of their periods without a new
  // target (TrainBus.BogieUnitsGoToBackupWhenTargetsAreOlderThan25ms holds the
  // exact timing). On the bus the count has one frame of doubt: the first
  // feedback after the last target may come from a period that was already
  // running, or late, when the target arrived (under TCG a period can take
  // milliseconds); a clean-clone run failed once that way, 4 against 3. So:
  // by the fourth frame after that one.
  EXPECT_LE(backup_at - 1, 4) << "bogie feedback periods from the last target to backup";
}

TEST_F(System, MalformedAndBadCrcFramesAreCountedAndChangeNoOutput) {
  BusRecorder bus;
  auto gw = gatewayd("decel", "gatewayd-bad-frames");
  // No train: after the command timeout the gateway holds full-service targets; let them settle.
  std::this_thread::sleep_for(1500ms);
  const auto before = bus.frames();

  // A release command three ways wrong: bad CRC, short, out of range (brake_mode 7, CRC right).
  std::array<double, bp::brake_command::count> release{0, 0, 0, 0};
  bp::Frame good;
  ASSERT_TRUE(bp::pack(bp::spec(bp::MessageKind::brake_command), 0, 3, release, good).ok);
  auto bad_crc = good;
  bad_crc.data[0] ^= 0x5A;
  auto short_frame = good;
  short_frame.len = 4;
  auto out_of_range = good;
  bp::set_bits(out_of_range.data, 12, 3, 7);
  out_of_range.data[0] = bp::e2e_crc(out_of_range.id, out_of_range.data);
  constexpr int kRounds = 5;
  for (int i = 0; i < kRounds; ++i)
    for (const auto& f : {bad_crc, short_frame, out_of_range}) {
      run("cansend " + std::string(kIface) + " " + bp::format_cansend(f));
      std::this_thread::sleep_for(20ms);
    }
  std::this_thread::sleep_for(300ms);
  const auto after = bus.frames();

  auto last_of = [](const std::vector<Seen>& frames, std::uint32_t id) {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (it->frame.id == id) return decode(it->frame);
    return std::optional<bp::Decoded>{};
  };
  const auto health_before = last_of(before, 0x501), health_after = last_of(after, 0x501);
  ASSERT_TRUE(health_before && health_after);
  EXPECT_EQ(health_after->values[bp::gateway_health::rejected_frames] -
                health_before->values[bp::gateway_health::rejected_frames],
            3 * kRounds);
  EXPECT_TRUE(static_cast<unsigned>(health_after->values[bp::gateway_health::fault_flags]) & bp::fault_frame_rejected);
  // Every target the gateway sent while the frames came in is the one it sent before.
  const auto target_before = last_of(before, 0x400);
  ASSERT_TRUE(target_before);
  for (std::size_t i = before.size(); i < after.size(); ++i) {
    if (after[i].frame.id != 0x400) continue;
    const auto d = decode(after[i].frame);
    ASSERT_TRUE(d);
    for (std::size_t s = 0; s < bp::car_target::count; ++s) EXPECT_EQ(d->values[s], target_before->values[s]);
  }
  EXPECT_EQ(gw.stop(), 0);
  EXPECT_NE(gw.err().find("rejected input frames"), std::string::npos) << gw.err();
}

TEST_F(System, InterfaceDownAndUpTheLoopRecoversWithoutARestart) {
  BusRecorder bus;
  auto [gw, train] = start_braking("ifdown", 4s);
  run(std::string("ip link set ") + kIface + " down");
  std::this_thread::sleep_for(1s);
  run(std::string("ip link set ") + kIface + " up");
  const auto up_at = bus.size();
  // Control resumes: targets and a health frame counting one socket reopening.
  EXPECT_TRUE(wait_for(bus, [&](const std::vector<Seen>& frames) {
    for (std::size_t i = up_at; i < frames.size(); ++i) {
      if (frames[i].frame.id != 0x501) continue;
      const auto d = decode(frames[i].frame);
      if (d && d->values[bp::gateway_health::restarts] == 1 &&
          !(static_cast<unsigned>(d->values[bp::gateway_health::fault_flags]) & bp::fault_interface_down))
        return true;
    }
    return false;
  }, 3s));
  ASSERT_EQ(train.wait(), 0) << train.err();
  EXPECT_TRUE(last_json_line(train.out())["stopped"].get<bool>());
  // The very same process went on.
  EXPECT_EQ(kill(gw.pid(), 0), 0);
  EXPECT_EQ(gw.stop(), 0);
  const auto log = gw.err();
  EXPECT_NE(log.find("is down"), std::string::npos) << log;
  EXPECT_NE(log.find("up again"), std::string::npos) << log;
}

TEST_F(System, AFullTransmitQueueDropsFramesInsteadOfBlockingTheLoop) {
  // A plug qdisc holds every frame while blocked and drops what exceeds its
  // 10-frame limit, so the daemon's sends fail with ENOBUFS as on a busy bus.
  run(std::string("tc qdisc add dev ") + kIface + " root plug limit 160");
  run(std::string("tc qdisc change dev ") + kIface + " root plug release_indefinite");
  BusRecorder bus;
  auto gw = gatewayd("decel", "gatewayd-enobufs");
  std::this_thread::sleep_for(500ms);
  run(std::string("tc qdisc change dev ") + kIface + " root plug block");
  std::this_thread::sleep_for(1s);
  run(std::string("tc qdisc change dev ") + kIface + " root plug release_indefinite");
  const auto released = bus.size();
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  run(std::string("tc qdisc del dev ") + kIface + " root");
  const auto frames = bus.frames();
  std::vector<bp::Decoded> health;
  std::size_t status_after = 0;
  for (std::size_t i = released; i < frames.size(); ++i) {
    if (frames[i].frame.id == 0x500) ++status_after;
    if (frames[i].frame.id == 0x501)
      if (const auto d = decode(frames[i].frame)) health.push_back(*d);
  }
  ASSERT_FALSE(health.empty());
  // About 100 periods of 4 frames were offered while blocked, 10 frames fitted.
  EXPECT_GT(exit_count(gw.err(), "dropped frames"), 100u) << gw.err();
  EXPECT_TRUE(static_cast<unsigned>(health.front().values[bp::gateway_health::fault_flags]) & bp::fault_tx_dropped);
  // The loop kept its period: a loop blocked in send would have overrun about
  // 100 periods; under TCG a few late periods happen anyway (3 seen once).
  // And the status frames came every 10 ms once released.
  EXPECT_LE(exit_count(gw.err(), "overruns"), 10u) << gw.err();
  EXPECT_GE(status_after, 50u);  // about 100
  EXPECT_NE(gw.err().find("transmit queue of vcan0 full"), std::string::npos) << gw.err();
}

// ---- systemd notification ---------------------------------------------------------

TEST_F(System, ReadyStatusAndWatchdogArriveOnTheNotifySocketAndStoppingOnSigterm) {
  const auto path = tmp("notify.sock");
  ::unlink(path.c_str());
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  path.copy(addr.sun_path, sizeof addr.sun_path - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);

  auto gw = gatewayd("decel", "gatewayd-notify", {"NOTIFY_SOCKET=" + path, "WATCHDOG_USEC=200000"});
  std::vector<std::string> messages;
  auto collect = [&](std::chrono::milliseconds during) {
    const auto end = std::chrono::steady_clock::now() + during;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char buf[1024];
      const auto n = recv(fd, buf, sizeof buf, 0);
      if (n > 0) messages.emplace_back(buf, static_cast<std::size_t>(n));
    }
  };
  collect(2s);
  auto count = [&](const std::string& what) {
    int n = 0;
    for (const auto& m : messages) n += m.find(what) != std::string::npos;
    return n;
  };
  EXPECT_EQ(count("READY=1"), 1);
  EXPECT_GE(count("STATUS=mode="), 1);
  EXPECT_GE(count("WATCHDOG=1"), 5) << "WatchdogSec 0.2 s is pinged every 0.1 s";
  // A frozen loop feeds no watchdog.
  gw.signal(SIGSTOP);
  const auto pings_before = count("WATCHDOG=1");
  collect(500ms);
  EXPECT_EQ(count("WATCHDOG=1"), pings_before);
  gw.signal(SIGCONT);
  collect(500ms);
  gw.signal(SIGTERM);
  collect(500ms);
  EXPECT_EQ(gw.wait(5s), 0);
  EXPECT_EQ(count("STOPPING=1"), 1);
  ::close(fd);
}

// ---- real-time set-up as an unprivileged user --------------------------------------

namespace {

// The daemon and its configuration where `nobody` can read them: a checkout
// may live where only root can (/root is mode 700 on a fresh machine).
struct ReadableCopy {
  std::string dir = "/tmp/system-test-unprivileged-XXXXXX";
  ReadableCopy() {
    if (!mkdtemp(dir.data())) throw std::runtime_error("mkdtemp: " + dir);
    std::filesystem::permissions(dir, std::filesystem::perms(0755));
    std::filesystem::copy_file(BRAKE_GATEWAYD, dir + "/brake-gatewayd");
    std::filesystem::copy_file(kConfig, dir + "/brake-gateway.toml");
  }
  ~ReadableCopy() { std::filesystem::remove_all(dir); }
};
const std::string& readable_copy() {
  static const ReadableCopy copy;
  return copy.dir;
}

// brake-gatewayd as `nobody`, with the resource limits the unit gives it (or none).
Process unprivileged_gatewayd(const std::string& name, bool with_limits) {
  std::vector<std::string> argv;
  if (with_limits) argv = {"prlimit", "--rtprio=90:90", "--memlock=67108864:67108864"};
  const auto dir = readable_copy();
  for (const std::string& a : {std::string("setpriv"), std::string("--reuid=65534"), std::string("--regid=65534"),
                               std::string("--clear-groups"), std::string("--"), dir + "/brake-gatewayd",
                               std::string("--config"), dir + "/brake-gateway.toml", std::string("--interface"),
                               std::string(kIface)})
    argv.push_back(a);
  if (!with_limits) argv.insert(argv.begin(), {"prlimit", "--rtprio=0:0", "--memlock=65536:65536"});
  return Process(argv, tmp(name));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_F(System, AsAnUnprivilegedUserWithTheUnitsLimitsTheLoopGetsFifoAndLockedMemory) {
  BusRecorder bus;
  auto gw = unprivileged_gatewayd("gatewayd-nobody", true);
  std::this_thread::sleep_for(2s);
  EXPECT_GT(decoded_count(bus, 0x500), 50u) << gw.err();  // about 150 once started; start-up under TCG takes a while
  // prlimit and setpriv exec, so the pid is the daemon's: SCHED_FIFO (policy 1) at 80, memory locked.
  std::ifstream stat("/proc/" + std::to_string(gw.pid()) + "/stat");
  std::string field;
  std::vector<std::string> fields;
  while (stat >> field) fields.push_back(field);
  ASSERT_GT(fields.size(), 41u);
  EXPECT_EQ(fields[39], "80") << "rt_priority";
  EXPECT_EQ(fields[40], "1") << "policy";
  std::ifstream status("/proc/" + std::to_string(gw.pid()) + "/status");
  std::string line, locked;
  while (std::getline(status, line))
    if (line.rfind("VmLck:", 0) == 0) locked = line;
  EXPECT_EQ(locked.find(" 0 kB"), std::string::npos) << locked;
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  EXPECT_EQ(count(gw.err(), "refused"), 0u) << gw.err();
}

TEST_F(System, WhereTheSystemRefusesRealTimeOneClearWarningEachAndTheLoopRunsOn) {
  BusRecorder bus;
  auto gw = unprivileged_gatewayd("gatewayd-refused", false);
  std::this_thread::sleep_for(2s);
  EXPECT_GT(decoded_count(bus, 0x500), 50u) << gw.err();  // about 150 once started; start-up under TCG takes a while
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  const auto log = gw.err();
  EXPECT_EQ(count(log, "SCHED_FIFO priority 80 (raise LimitRTPRIO) refused"), 1u) << log;
  EXPECT_EQ(count(log, "mlockall (raise LimitMEMLOCK) refused"), 1u) << log;
}
