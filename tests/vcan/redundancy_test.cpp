// Hot standby on vcan (run through tests/vm/run-in-vm): two brake-gatewayd on
// one bus with brake-plant. Takeover after SIGKILL, bumpless; a frozen master
// that resumes yields; started together, exactly one master; a standby whose
// own bus goes down and up stays standby. Periods are
// counted on the bus in the standby's own status frames, so that TCG's slow
// clock does not decide the figures.
#include <fstream>
#include <regex>
#include <sstream>

#include "system_fixture.hpp"

using namespace brake::test;
using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kStatusA = 0x500, kStatusB = 0x508, kSupervisionA = 0x502, kSupervisionB = 0x50A;
std::uint32_t status_of(int node) { return node == 0 ? kStatusA : kStatusB; }
std::uint32_t supervision_of(int node) { return node == 0 ? kSupervisionA : kSupervisionB; }

// The shipped configuration as one of the two units.
std::string unit_config(int node, int priority) {
  std::ifstream in(kConfig);
  std::stringstream text;
  text << in.rdbuf();
  auto s = std::regex_replace(text.str(), std::regex("\n\\[redundancy\\][^\n]*\nenabled = false"),
                              "\n[redundancy]\nenabled = true");
  s = std::regex_replace(s, std::regex("\nnode = 0"), "\nnode = " + std::to_string(node));
  s = std::regex_replace(s, std::regex("\npriority = 1 "), "\npriority = " + std::to_string(priority) + " ");
  const auto file = tmp("redundancy-node" + std::to_string(node) + ".toml");
  std::ofstream(file) << s;
  return file;
}

Process unit(int node, int priority, const std::string& name, const std::string& iface = kIface) {
  return Process({BRAKE_GATEWAYD, "--config", unit_config(node, priority), "--interface", iface, "--mode", "decel"},
                 tmp(name));
}

bp::GatewayRole role_of(const bp::Frame& f) {
  const auto d = decode(f);
  return d ? static_cast<bp::GatewayRole>(d->values[bp::gateway_supervision::role]) : bp::GatewayRole::single;
}

// The takeover after `after_s`, from the bus (CarTarget.node says who sent
// it): the master's last targets and the other node's first.
struct Takeover {
  double last_master_s = -1, first_standby_s = -1;
  std::size_t standby_periods = 0;  // the standby's status frames between the two
  std::array<double, bp::kMaxBogies> last{}, first{};
};

Takeover takeover_after(const std::vector<Seen>& frames, double after_s, int master = 0) {
  const int standby = 1 - master;
  const auto standby_status = status_of(standby);
  Takeover t;
  auto put = [](std::array<double, bp::kMaxBogies>& into, const bp::Decoded& d) {
    into[bp::bogie_instance(d.instance, 0)] = d.values[bp::car_target::bogie1_target_pressure];
    into[bp::bogie_instance(d.instance, 1)] = d.values[bp::car_target::bogie2_target_pressure];
  };
  for (const auto& s : frames) {
    const auto d = decode(s.frame);
    if (!d || d->message->kind != bp::MessageKind::car_target || s.time_s < after_s - 1.0) continue;
    if (d->values[bp::car_target::node] == master && t.first_standby_s < 0) {
      t.last_master_s = s.time_s;
      put(t.last, *d);
    } else if (d->values[bp::car_target::node] == standby && s.time_s > after_s - 0.1 &&
               (t.first_standby_s < 0 || s.time_s < t.first_standby_s + 0.005)) {
      if (t.first_standby_s < 0) t.first_standby_s = s.time_s;
      put(t.first, *d);
    }
  }
  for (const auto& s : frames)
    t.standby_periods += s.frame.id == standby_status && s.time_s > t.last_master_s && s.time_s < t.first_standby_s;
  return t;
}

// Periods in which CarTarget for a car came from both units, from `from_s`
// on (CarTarget.node says which): two masters show as the sender of a car's
// targets switching back and forth within a period, a takeover as one switch
// after a gap of the takeover time.
std::size_t two_master_periods(const std::vector<Seen>& frames, double from_s) {
  std::map<std::uint32_t, std::pair<double, double>> last;  // car's ID -> its last sender's node, time
  std::size_t doubled = 0;
  for (const auto& s : frames) {
    const auto d = decode(s.frame);
    if (!d || d->message->kind != bp::MessageKind::car_target || s.time_s < from_s) continue;
    const double node = d->values[bp::car_target::node];
    if (const auto it = last.find(s.frame.id);
        it != last.end() && it->second.first != node && s.time_s - it->second.second < 0.015)
      ++doubled;
    last[s.frame.id] = {node, s.time_s};
  }
  return doubled;
}

// The node whose last supervision on the bus claimed master; -1 for none.
int current_master(const BusRecorder& bus) {
  int master = -1;
  for (const auto& s : bus.frames())
    if ((s.frame.id == kSupervisionA || s.frame.id == kSupervisionB) && role_of(s.frame) == bp::GatewayRole::master)
      master = s.frame.id == kSupervisionA ? 0 : 1;
  return master;
}

// Both units, then brake-plant braking from 60 km/h. The bus is judged from
// `braking_from` on: a new process under TCG may miss two periods before it
// runs smoothly, and the other unit then takes over for a period.
struct BrakingPair {
  BusRecorder bus;
  Process a, b, train;
  double braking_from = 0;
  explicit BrakingPair(const std::string& name)
      : a(unit(0, 2, "gatewayd-" + name + "-a")),
        b(unit(1, 1, "gatewayd-" + name + "-b")),
        train((std::this_thread::sleep_for(500ms), realtime_plant(short_scenario(), "plant-" + name))) {
    std::this_thread::sleep_for(1s);
    braking_from = bus_time_now_s();
  }
};

// The longest silence of one unit's GatewayStatus on the bus within [from_s, to_s].
double longest_silence_s(const std::vector<Seen>& frames, std::uint32_t status_id, double from_s, double to_s) {
  double longest = 0, last = -1;
  for (const auto& s : frames) {
    if (s.frame.id != status_id || s.time_s < from_s) continue;
    if (s.time_s > to_s) break;
    if (last >= 0) longest = std::max(longest, s.time_s - last);
    last = s.time_s;
  }
  return longest;
}

// Role changes in one unit's supervision frames within [from_s, to_s].
std::size_t role_changes(const std::vector<Seen>& frames, std::uint32_t supervision_id, double from_s, double to_s) {
  std::size_t changes = 0;
  std::optional<bp::GatewayRole> last;
  for (const auto& s : frames) {
    if (s.frame.id != supervision_id || s.time_s < from_s || s.time_s > to_s) continue;
    const auto role = role_of(s.frame);
    changes += last && *last != role;
    last = role;
  }
  return changes;
}

std::size_t beyond(std::size_t changes, std::size_t provoked) { return changes > provoked ? changes - provoked : 0; }

// TCG is no real-time machine: a unit that stalls for longer than the
// takeover time is rightly replaced by the other, and a run in which that
// happened says nothing about the case under test. A run is disturbed when
// a role changed that the test did not provoke *and* a unit was silent past
// the takeover time to explain it; a change without such a silence is the
// gateway's fault, and that run is judged.
constexpr double kTakeoverS = 0.020;
std::string disturbance(std::size_t unprovoked_changes, double silent_s) {
  if (unprovoked_changes == 0 || silent_s <= kTakeoverS) return {};
  return std::to_string(unprovoked_changes) + " role changes nobody provoked, a unit silent for " +
         std::to_string(std::lround(silent_s * 1e3)) + " ms";
}

// Runs `attempt` (which fills a result with `disturbed`, empty for a clean
// run) up to four times while the host disturbed it; the last run is judged.
template <class Run, class Attempt>
Run undisturbed(const char* what, Attempt attempt) {
  Run r;
  attempt(r);
  for (int n = 2; n <= 4 && !r.disturbed.empty(); ++n) {
    std::cout << what << ": run " << n - 1 << " disturbed by the host (" << r.disturbed << "); again\n";
    r = Run{};
    attempt(r);
  }
  return r;
}

class Redundancy : public System {};

}  // namespace

namespace {

struct KillRun {
  std::vector<Seen> frames;
  int master = -1;
  double braking_from = 0, killed_at = 0;
  std::string standby_log, disturbed;
  nlohmann::json can;
};

void kill_run(KillRun& r) {
  BrakingPair pair("kill");
  auto &a = pair.a, &b = pair.b, &train = pair.train;
  std::this_thread::sleep_for(2s);
  r.master = current_master(pair.bus);
  ASSERT_GE(r.master, 0) << a.err() << b.err();
  auto& killed = r.master == 0 ? a : b;
  auto& standby = r.master == 0 ? b : a;
  r.killed_at = bus_time_now_s();
  killed.signal(SIGKILL);
  killed.wait(2s);
  ASSERT_EQ(train.wait(), 0) << train.err();
  EXPECT_EQ(standby.stop(), 0) << standby.err();
  r.frames = pair.bus.frames();
  r.braking_from = pair.braking_from;
  r.standby_log = standby.err();
  r.can = last_json_line(train.out());
  const double end = r.frames.back().time_s;
  const int survivor = 1 - r.master;
  r.disturbed = disturbance(role_changes(r.frames, supervision_of(r.master), r.braking_from, r.killed_at) +
                                beyond(role_changes(r.frames, supervision_of(survivor), r.braking_from, end), 1),
                            std::max(longest_silence_s(r.frames, status_of(r.master), r.braking_from, r.killed_at),
                                     longest_silence_s(r.frames, status_of(survivor), r.braking_from, end)));
  // Alone after the kill, a stall of the new master past the bogie units' 25 ms puts them on backup.
  if (const double silent_s = longest_silence_s(r.frames, status_of(survivor), r.killed_at, end);
      r.disturbed.empty() && silent_s > 0.025)
    r.disturbed = "the new master silent for " + std::to_string(std::lround(silent_s * 1e3)) + " ms";
}

}  // namespace

TEST_F(Redundancy, TheMasterKilledMidBrakeIsReplacedWithinTheTakeoverTimeBumplessly) {
  const auto r = undisturbed<KillRun>("kill", kill_run);
  ASSERT_FALSE(HasFatalFailure());
  // The master: node 0 of the higher priority, unless TCG stalled it past the
  // takeover time once (it then yielded to node 1, as it should).
  const int master = r.master;
  const auto& frames = r.frames;
  EXPECT_EQ(two_master_periods(frames, r.braking_from), 0u);
  const auto t = takeover_after(frames, r.killed_at, master);
  std::cout << "takeover from node " << master << ": the master's last CarTarget at " << t.last_master_s
            << ", the standby's first " << (t.first_standby_s - t.last_master_s) * 1e3 << " ms later, "
            << t.standby_periods << " standby periods between\n" << r.standby_log;
  ASSERT_GT(t.first_standby_s, 0) << "the standby never took over";
  EXPECT_LE(t.standby_periods, 3u) << "the takeover time (2 periods) plus one of doubt";
  EXPECT_NE(r.standby_log.find("hot standby: node " + std::to_string(1 - master) + " took over as master"),
            std::string::npos) << r.standby_log;
  // Bumpless: no target moved by more than the rate limit (600 kPa/s: 6 kPa a period) per period of the gap.
  const double per_period_pa = 600e3 * 0.010;
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LE(std::abs(t.first[i] - t.last[i]), per_period_pa * static_cast<double>(t.standby_periods + 1) + 1000)
        << "bogie " << i + 1;
  // The bogie units accepted the standby's first frames (the alive counter went on) and barely noticed.
  std::map<std::uint32_t, int> backup;
  for (const auto& s : frames)
    if (const auto d = decode(s.frame); d && d->message->kind == bp::MessageKind::bogie_feedback && s.time_s > r.killed_at)
      backup[s.frame.id] += d->values[bp::bogie_feedback::backup_active] != 0;
  for (const auto& [id, periods] : backup) EXPECT_LE(periods, 1) << std::hex << id;
  // The stop, as without the failure.
  Process sim({BRAKE_SIM, "--scenario", short_scenario(), "--mode", "decel", "--json"}, tmp("sim-redundancy"));
  ASSERT_EQ(sim.wait(), 0) << sim.err();
  const auto& can = r.can;
  const auto lockstep = last_json_line(sim.out());
  std::cout << "CAN:      " << can.dump() << "\nlockstep: " << lockstep.dump() << "\n";
  EXPECT_TRUE(can["stopped"].get<bool>());
  EXPECT_NEAR(can["stop_distance_m"].get<double>(), lockstep["stop_distance_m"].get<double>(),
              0.02 * lockstep["stop_distance_m"].get<double>());
  EXPECT_LE(std::abs(can["avg_decel_diff"].get<double>()), 0.1);
  EXPECT_LE(std::abs(can["max_inst_decel_diff"].get<double>()),
            std::abs(lockstep["max_inst_decel_diff"].get<double>()) + 0.05);
}

namespace {

struct FrozenRun {
  std::vector<Seen> frames;
  int master = -1;
  double braking_from = 0, frozen_at = 0, resumed_at = 0, stopping_at = 0;
  std::string frozen_log, standby_log, disturbed;
};

void frozen_run(FrozenRun& r) {
  BrakingPair pair("frozen");
  auto &a = pair.a, &b = pair.b, &train = pair.train;
  std::this_thread::sleep_for(1s);
  r.master = current_master(pair.bus);  // node 0, unless TCG stalled it once (see the test above)
  ASSERT_GE(r.master, 0) << a.err() << b.err();
  auto& frozen = r.master == 0 ? a : b;
  auto& standby = r.master == 0 ? b : a;
  r.frozen_at = bus_time_now_s();
  frozen.signal(SIGSTOP);
  std::this_thread::sleep_for(1s);
  frozen.signal(SIGCONT);
  r.resumed_at = bus_time_now_s();
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(train.wait(), 0) << train.err();
  r.stopping_at = bus_time_now_s();
  // The resumed one first: a master stopped on purpose hands over to the standby.
  EXPECT_EQ(frozen.stop(), 0) << frozen.err();
  EXPECT_EQ(standby.stop(), 0) << standby.err();
  r.frames = pair.bus.frames();
  r.braking_from = pair.braking_from;
  r.frozen_log = frozen.err();
  r.standby_log = standby.err();
  // Provoked: the standby's takeover, the frozen one's yield after the resume.
  const int frozen_node = r.master, standby_node = 1 - r.master;
  r.disturbed = disturbance(
      role_changes(r.frames, supervision_of(frozen_node), r.braking_from, r.frozen_at) +
          beyond(role_changes(r.frames, supervision_of(frozen_node), r.resumed_at, r.stopping_at), 1) +
          beyond(role_changes(r.frames, supervision_of(standby_node), r.braking_from, r.stopping_at), 1),
      std::max({longest_silence_s(r.frames, status_of(standby_node), r.braking_from, r.stopping_at),
                longest_silence_s(r.frames, status_of(frozen_node), r.braking_from, r.frozen_at),
                longest_silence_s(r.frames, status_of(frozen_node), r.resumed_at + 0.1, r.stopping_at)}));
}

}  // namespace

TEST_F(Redundancy, AMasterFrozenForASecondYieldsWhenItResumesAndNoPeriodHasTwoMasters) {
  const auto r = undisturbed<FrozenRun>("frozen", frozen_run);
  ASSERT_FALSE(HasFatalFailure());
  std::cout << "frozen:\n" << r.frozen_log << "standby:\n" << r.standby_log;
  EXPECT_GT(takeover_after(r.frames, r.frozen_at, r.master).first_standby_s, 0) << "the standby took over";
  // After the resume the frozen one says standby; it claimed master in none of its frames.
  const auto frozen_supervision = supervision_of(r.master);
  std::size_t master_after = 0, supervision_after = 0;
  for (const auto& s : r.frames) {
    if (s.frame.id != frozen_supervision || s.time_s < r.resumed_at || s.time_s > r.stopping_at) continue;
    ++supervision_after;
    master_after += role_of(s.frame) == bp::GatewayRole::master;
  }
  EXPECT_GT(supervision_after, 10u);
  EXPECT_EQ(master_after, 0u) << r.frozen_log;
  EXPECT_NE(r.frozen_log.find("yields to the other master"), std::string::npos) << r.frozen_log;
  EXPECT_EQ(two_master_periods(r.frames, r.braking_from), 0u) << "never two masters, also not at the resume";
}

namespace {

// Two units started at once, judged from their frames until they are stopped.
constexpr std::uint32_t kBogie1Feedback = 0x200;

struct StartRun {
  std::vector<Seen> frames;  // both units' supervision, and bogie 1's feedback
  std::string disturbed;
};

bool supervision(const Seen& s) { return s.frame.id == kSupervisionA || s.frame.id == kSupervisionB; }

// The first master's own frames before its first claim; 0 for no master.
std::size_t frames_before_first_master(const std::vector<Seen>& frames) {
  std::map<std::uint32_t, std::size_t> before;
  for (const auto& s : frames) {
    if (!supervision(s)) continue;
    if (role_of(s.frame) == bp::GatewayRole::master) return before[s.frame.id];
    ++before[s.frame.id];
  }
  return 0;
}

void start_run(StartRun& r) {
  auto train = realtime_plant(short_scenario(), "plant-together");
  std::this_thread::sleep_for(500ms);
  BusRecorder bus({bs::Filter::standard(kSupervisionA, 0x7F7), bs::Filter::standard(kBogie1Feedback, 0x7FF)});
  auto a = unit(0, 2, "gatewayd-together-a");
  auto b = unit(1, 1, "gatewayd-together-b");
  // Both on the bus (a loaded TCG host can take a second to start them), then 1.5 s.
  auto both_heard = [](const std::vector<Seen>& frames) {
    bool heard_a = false, heard_b = false;
    for (const auto& s : frames) {
      heard_a |= s.frame.id == kSupervisionA;
      heard_b |= s.frame.id == kSupervisionB;
    }
    return heard_a && heard_b;
  };
  EXPECT_TRUE(wait_for(bus, both_heard, 5s));
  std::this_thread::sleep_for(1500ms);
  const auto stop_at = bus_time_now_s();  // after it, the one left takes over, as it should
  a.signal(SIGTERM);
  b.signal(SIGTERM);
  EXPECT_EQ(a.wait(5s), 0) << a.err();
  EXPECT_EQ(b.wait(5s), 0) << b.err();
  train.stop();
  for (const auto& s : bus.frames())
    if (s.time_s <= stop_at) r.frames.push_back(s);
  // Provoked: one unit's start-up as master (through standby while it did
  // not hear the train yet), the other's as standby. A master later than
  // the listen time plus two periods counts as unprovoked too; a stall of
  // the train can explain it (no unit becomes master on stale inputs).
  r.disturbed = disturbance(beyond(role_changes(r.frames, kSupervisionA, 0, stop_at) +
                                       role_changes(r.frames, kSupervisionB, 0, stop_at), 3) +
                                (frames_before_first_master(r.frames) > 12),
                            std::max({longest_silence_s(r.frames, kSupervisionA, 0, stop_at),
                                      longest_silence_s(r.frames, kSupervisionB, 0, stop_at),
                                      longest_silence_s(r.frames, kBogie1Feedback, 0, stop_at)}));
}

}  // namespace

TEST_F(Redundancy, StartedTogetherTenTimesExactlyOneBecomesMaster) {
  for (int run = 0; run < 10; ++run) {
    const auto r = undisturbed<StartRun>("started together", start_run);
    // Per node: the role of its latest frame, and how often both latest said master.
    std::map<std::uint32_t, bp::GatewayRole> latest;
    std::map<std::uint32_t, std::size_t> claims_against;  // a node's claims while the other's latest claimed too
    std::uint32_t first_master = 0;
    for (const auto& s : r.frames) {
      if (!supervision(s)) continue;
      const auto role = role_of(s.frame);
      if (role == bp::GatewayRole::master && !first_master) first_master = s.frame.id;
      latest[s.frame.id] = role;
      const auto other = s.frame.id == kSupervisionA ? kSupervisionB : kSupervisionA;
      claims_against[s.frame.id] += role == bp::GatewayRole::master && latest[other] == bp::GatewayRole::master;
    }
    const auto masters = std::count_if(latest.begin(), latest.end(),
                                       [](const auto& l) { return l.second == bp::GatewayRole::master; });
    EXPECT_EQ(masters, 1) << "run " << run;
    // The first master within its listen time (10 periods) plus two, in its own frames.
    ASSERT_NE(first_master, 0u) << "run " << run;
    EXPECT_LE(frames_before_first_master(r.frames), 12u) << "run " << run << std::hex << " 0x" << first_master;
    // Two claims resolve within a period of the one that yields: its claim,
    // and at most one more sent before the other's claim reached it.
    for (const auto& [id, role] : latest) {
      if (role == bp::GatewayRole::master) continue;
      EXPECT_LE(claims_against[id], 2u) << "run " << run << std::hex << " 0x" << id;
    }
  }
}

namespace {

// The standby on a second vcan joined to the bus by the kernel's CAN gateway
// (cangw, both ways; -e: vcan delivers a routed frame to its own sockets only
// as an echo), so that its own interface goes down and up while the master,
// the train and the recorder stay on theirs.
struct BusDownRun {
  std::vector<Seen> frames;
  double braking_from = 0, up_at = 0, stopping_at = 0;
  std::string master_log, standby_log, disturbed;
};

void bus_down_run(BusDownRun& r) {
  run("cangw -A -s vcan0 -d vcan1 -e && cangw -A -s vcan1 -d vcan0 -e");
  BusRecorder bus;
  auto a = unit(0, 2, "gatewayd-busdown-a");
  auto b = unit(1, 1, "gatewayd-busdown-b", "vcan1");
  std::this_thread::sleep_for(500ms);
  auto train = realtime_plant(short_scenario(), "plant-busdown");
  std::this_thread::sleep_for(1500ms);
  r.braking_from = bus_time_now_s();
  const bool master_a = current_master(bus) == 0;
  run("ip link set vcan1 down");
  std::this_thread::sleep_for(1s);
  r.up_at = bus_time_now_s();
  run("ip link set vcan1 up");
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(train.wait(), 0) << train.err();
  r.stopping_at = bus_time_now_s();
  EXPECT_EQ(b.stop(), 0) << b.err();
  EXPECT_EQ(a.stop(), 0) << a.err();
  run("cangw -F");
  r.frames = bus.frames();
  r.master_log = a.err();
  r.standby_log = b.err();
  // No role change is provoked; only the master's stalls can explain one
  // (the standby's own silence is the test).
  r.disturbed = master_a ? disturbance(role_changes(r.frames, kSupervisionA, r.braking_from, r.stopping_at) +
                                           role_changes(r.frames, kSupervisionB, r.braking_from, r.stopping_at),
                                       longest_silence_s(r.frames, kStatusA, r.braking_from, r.stopping_at))
                         : "node 0 was not master when the bus went down";
}

}  // namespace

TEST_F(Redundancy, AStandbyWhoseBusGoesDownAndUpNeverTakesOverAndReturnsAsStandby) {
  const auto r = undisturbed<BusDownRun>("standby's bus down", bus_down_run);
  ASSERT_FALSE(HasFatalFailure());
  std::cout << "standby:\n" << r.standby_log;

  // Node 1 sent no CarTarget, and its supervision never claimed master.
  std::size_t node1_targets = 0, b_master = 0, a_not_master = 0, b_after_up = 0, b_ready_after_up = 0;
  for (const auto& s : r.frames) {
    if (s.time_s < r.braking_from || s.time_s > r.stopping_at) continue;
    const auto d = decode(s.frame);
    if (d && d->message->kind == bp::MessageKind::car_target) node1_targets += d->values[bp::car_target::node] == 1;
    if (s.frame.id == kSupervisionA) a_not_master += role_of(s.frame) != bp::GatewayRole::master;
    if (s.frame.id != kSupervisionB) continue;
    b_master += role_of(s.frame) == bp::GatewayRole::master;
    if (s.time_s > r.up_at) {
      ++b_after_up;
      b_ready_after_up += d && d->values[bp::gateway_supervision::ready] != 0;
    }
  }
  EXPECT_EQ(node1_targets, 0u) << "the standby never took over";
  EXPECT_EQ(b_master, 0u);
  EXPECT_EQ(a_not_master, 0u) << r.master_log;
  // Back on the bus as a ready standby.
  EXPECT_GT(b_after_up, 20u) << "its status returned";
  EXPECT_GT(b_ready_after_up, b_after_up / 2) << "ready to take over again";
  EXPECT_NE(r.standby_log.find("CAN interface vcan1 is down"), std::string::npos) << r.standby_log;
  EXPECT_NE(r.standby_log.find("CAN interface vcan1 is up again"), std::string::npos) << r.standby_log;
  EXPECT_EQ(r.standby_log.find("took over"), std::string::npos) << r.standby_log;
  EXPECT_EQ(r.standby_log.find("does not follow its target"), std::string::npos)
      << "the bogies follow the master's targets, not the standby's own";
}
