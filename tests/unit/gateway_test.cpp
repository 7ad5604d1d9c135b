// The gateway period: what reaches the controller, what is rejected and
// counted, when inputs go stale, and what goes out on the bus.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "brake/gateway/gateway.hpp"
#include "brake/plant/train_bus.hpp"
#include "brake/proto/codec.hpp"
#include "brake/runtime/alloc_counter.hpp"

namespace bc = brake::control;
namespace bg = brake::gateway;
namespace bp = brake::proto;
namespace bpl = brake::plant;

namespace {

constexpr double kPeriod = 0.010;

// The train's frames for one period, as the plant sends them.
struct Train {
  bc::Config config = bc::paper_test_train();
  bpl::Scenario scenario;
  bpl::TrainModel model{config.train, scenario};
  bpl::TrainBus bus{config.train, scenario};

  Train() = default;
  Train(bpl::Scenario s, bc::Mode mode) : scenario(std::move(s)) { config.control.mode = mode; }

  void send_to(bg::Gateway& gateway, double now, bool braking = true) {
    for (const auto& f : bus.frames(model, braking)) gateway.receive(f, now);
  }
};

bp::Decoded decode(const bp::Frame& f) {
  bp::Decoded d;
  EXPECT_EQ(bp::unpack(f, d), bp::FrameError::none);
  return d;
}

const bp::Frame* find(std::span<const bp::Frame> frames, std::uint32_t id) {
  for (const auto& f : frames)
    if (f.id == id) return &f;
  return nullptr;
}

std::uint16_t health_flags(std::span<const bp::Frame> frames) {
  return static_cast<std::uint16_t>(decode(*find(frames, 0x501)).values[bp::gateway_health::fault_flags]);
}

bp::Frame bogie_frame(std::uint8_t counter, double speed = 30.0) {
  std::array<double, bp::bogie_feedback::count> v{speed, speed, 200e3, 500e3, 0, 0, 0};
  bp::Frame f;
  EXPECT_TRUE(bp::pack(bp::spec(bp::MessageKind::bogie_feedback), 0, counter, v, f).ok);
  return f;
}

}  // namespace

TEST(Gateway, SendsOneTargetPerCarThenStatusHealthAndSupervision) {
  Train train;
  bg::Gateway gateway(train.config, {});
  train.send_to(gateway, 0);
  const auto frames = gateway.step(0);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[4].id, 0x502u);
  EXPECT_EQ(frames[0].id, 0x400u);
  EXPECT_EQ(frames[1].id, 0x401u);
  EXPECT_EQ(frames[2].id, 0x500u);
  EXPECT_EQ(frames[3].id, 0x501u);
  EXPECT_EQ(health_flags(frames), 0);
  // The target pressure rises at its rate limit: 1.5 MPa/s is 15 kPa per period.
  EXPECT_DOUBLE_EQ(decode(frames[0]).values[bp::car_target::bogie1_target_pressure], 15e3);
  // Full service at 140 km/h, AW3, preset friction, after 2 s: every bogie brakes, below p_max.
  std::span<const bp::Frame> later;
  for (int k = 1; k <= 200; ++k) {
    train.send_to(gateway, k * kPeriod);
    later = gateway.step(k * kPeriod);
  }
  for (std::size_t car = 0; car < 2; ++car)
    for (auto signal : {bp::car_target::bogie1_target_pressure, bp::car_target::bogie2_target_pressure}) {
      const double p = decode(later[car]).values[signal];
      EXPECT_GT(p, 150e3) << car;
      EXPECT_LE(p, 600e3) << car;
    }
}

TEST(Gateway, CountersAdvanceOnEveryFrameItSends) {
  Train train;
  bg::Gateway gateway(train.config, {});
  for (int k = 0; k < 20; ++k) {
    train.send_to(gateway, k * kPeriod);
    for (const auto& f : gateway.step(k * kPeriod)) EXPECT_EQ(decode(f).counter, k % 16) << f.id;
  }
}

TEST(InputImage, RejectsBadLengthCrcRangeCounterAndForeignSendersAndCountsEach) {
  const auto config = bc::paper_test_train();
  bg::InputImage image(config.train, {});
  EXPECT_TRUE(image.receive(bogie_frame(0), 0));

  auto short_frame = bogie_frame(1);
  short_frame.len = 7;
  EXPECT_FALSE(image.receive(short_frame, 0));
  auto bad_crc = bogie_frame(1);
  bad_crc.data[0] ^= 0x01;
  EXPECT_FALSE(image.receive(bad_crc, 0));
  auto out_of_range = bogie_frame(1);
  bp::set_bits(out_of_range.data, 12, 15, 0x7FFF);  // 65.5 m/s: above the signal's 60 m/s
  out_of_range.data[0] = bp::e2e_crc(out_of_range.id, out_of_range.data);
  EXPECT_FALSE(image.receive(out_of_range, 0));
  EXPECT_FALSE(image.receive(bogie_frame(0), 0));  // repeated counter: stuck or replayed
  // Bogie 5 does not exist in a 2-car train (bogies 0..3).
  std::array<double, bp::bogie_feedback::count> v{1, 1, 0, 300e3, 0, 0, 0};
  bp::Frame foreign;
  ASSERT_TRUE(bp::pack(bp::spec(bp::MessageKind::bogie_feedback), 5, 0, v, foreign).ok);
  EXPECT_FALSE(image.receive(foreign, 0));

  const auto& r = image.rejections();
  EXPECT_EQ(r[bg::Rejection::length], 1u);
  EXPECT_EQ(r[bg::Rejection::crc], 1u);
  EXPECT_EQ(r[bg::Rejection::out_of_range], 1u);
  EXPECT_EQ(r[bg::Rejection::counter], 1u);
  EXPECT_EQ(r[bg::Rejection::unexpected_sender], 1u);
  EXPECT_EQ(r.total(), 5u);
  // None of them reached the controller's inputs.
  EXPECT_DOUBLE_EQ(image.snapshot(0).bogies[0].axle_speed_mps[0], 30.0);
}

TEST(InputImage, FeedbackGoesStaleAfterItsTimeoutAndASilentSenderMayRestartItsCounter) {
  const auto config = bc::paper_test_train();
  const bg::Timeouts timeouts{.command_s = 0.1, .feedback_s = 0.025, .ed_s = 0.025};
  bg::InputImage image(config.train, timeouts);
  ASSERT_TRUE(image.receive(bogie_frame(7), 1.000));
  EXPECT_TRUE(image.snapshot(1.020).bogies[0].speed_valid);
  EXPECT_TRUE(image.snapshot(1.025).bogies[0].pressure_valid);
  EXPECT_FALSE(image.snapshot(1.026).bogies[0].speed_valid);
  EXPECT_FALSE(image.snapshot(1.026).bogies[1].speed_valid);  // never heard of
  EXPECT_FALSE(image.snapshot(1.026).command.valid);
  // After its timeout a sender may come back with any counter (it restarted).
  EXPECT_TRUE(image.receive(bogie_frame(2), 1.100));
  // Within the timeout a jump is a skip and is rejected.
  EXPECT_FALSE(image.receive(bogie_frame(9), 1.110));
}

TEST(Gateway, LostFeedbackIsReportedWithinThreePeriodsAndLostCommandBrakes) {
  Train train;
  bg::Gateway gateway(train.config, {});
  double now = 0;
  for (int k = 0; k < 100; ++k, now += kPeriod) {
    train.send_to(gateway, now);
    gateway.step(now);
  }
  // The train falls silent after the frames of the last period (consumed at now - kPeriod).
  int periods_to_stale = 0;
  std::span<const bp::Frame> frames;
  for (int k = 1; k <= 3 && !(health_flags(frames = gateway.step(now)) & bp::fault_speed_stale); ++k, now += kPeriod)
    periods_to_stale = k + 1;
  EXPECT_TRUE(health_flags(frames) & bp::fault_speed_stale);
  EXPECT_LE(periods_to_stale, 3);
  // A late frame is ridden through; lost for longer than ride_through_s (0.5 s), the mode degrades.
  EXPECT_EQ(decode(*find(frames, 0x500)).values[bp::gateway_status::degraded], 0);
  for (int k = 0; k < 50; ++k, now += kPeriod) frames = gateway.step(now);
  EXPECT_EQ(decode(*find(frames, 0x500)).values[bp::gateway_status::degraded], 1);
  // Then the command times out: loss of command means brake (full service from the fallback).
  for (int k = 0; k < 15; ++k, now += kPeriod) frames = gateway.step(now);
  EXPECT_TRUE(health_flags(frames) & bp::fault_command_stale);
  EXPECT_EQ(decode(*find(frames, 0x500)).values[bp::gateway_status::brake_active], 1);
  EXPECT_GT(decode(*find(frames, 0x400)).values[bp::car_target::bogie1_target_pressure], 100e3);
}

TEST(Gateway, RejectedFramesShowInHealthAndChangeNoOutput) {
  Train train;
  bg::Gateway reference(train.config, {});
  bg::Gateway attacked(train.config, {});
  Train train2;
  double now = 0;
  for (int k = 0; k < 50; ++k, now += kPeriod) {
    train.send_to(reference, now);
    train2.send_to(attacked, now);
    // A release command with a broken CRC, and a truncated one: neither may release the brakes.
    std::array<double, bp::brake_command::count> release{0, 0, 0, 0};
    bp::Frame f;
    bp::pack(bp::spec(bp::MessageKind::brake_command), 0, static_cast<std::uint8_t>(k + 1), release, f);
    f.data[0] ^= 0x80;
    attacked.receive(f, now);
    f.len = 3;
    attacked.receive(f, now);
    const auto a = reference.step(now);
    const auto b = attacked.step(now);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(a[i], b[i]) << "CarTarget of car " << i << " at period " << k;
    EXPECT_TRUE(health_flags(b) & bp::fault_frame_rejected);
  }
  EXPECT_EQ(attacked.health().counters().rejected_frames, 100u);
  EXPECT_EQ(decode(*find(attacked.step(now), 0x501)).values[bp::gateway_health::rejected_frames], 100);
  EXPECT_EQ(attacked.inputs().rejections()[bg::Rejection::crc], 50u);
  EXPECT_EQ(attacked.inputs().rejections()[bg::Rejection::length], 50u);
}

TEST(Gateway, AnotherGatewaysBrokenFrameIsCountedByReasonAndChangesNoRole) {
  Train train;
  bg::Gateway standby(train.config, {}, {true, 1, 1, 2, 0.1});
  double now = 0;
  for (int k = 0; k < 30; ++k, now += kPeriod) {
    train.send_to(standby, now);
    // The partner's claim to be master with a broken CRC, and a truncated CarTarget.
    std::array<double, bp::gateway_supervision::count> claim{};
    claim[bp::gateway_supervision::role] = static_cast<double>(bg::Role::master);
    claim[bp::gateway_supervision::priority] = 2;
    bp::Frame f;
    bp::pack(bp::spec(bp::MessageKind::gateway_supervision), 0, static_cast<std::uint8_t>(k), claim, f);
    f.data[0] ^= 0x01;
    standby.receive(f, now);
    std::array<double, bp::car_target::count> target{};
    bp::pack(bp::spec(bp::MessageKind::car_target), 0, static_cast<std::uint8_t>(k), target, f);
    f.len = 5;
    standby.receive(f, now);
    standby.step(now);
  }
  EXPECT_EQ(standby.inputs().rejections()[bg::Rejection::crc], 30u);
  EXPECT_EQ(standby.inputs().rejections()[bg::Rejection::length], 30u);
  EXPECT_EQ(standby.health().counters().rejected_frames, 60u);
  // Neither was heard as a master: alone on the bus, it became master itself.
  EXPECT_EQ(standby.redundancy().role(), bg::Role::master);
  EXPECT_FALSE(standby.redundancy().foreign_master());
}

TEST(Gateway, OfflineStatusSaysOffline) {
  Train train;
  bg::Gateway gateway(train.config, {});
  const auto f = gateway.offline_status();
  EXPECT_EQ(f.id, 0x500u);
  EXPECT_EQ(decode(f).values[bp::gateway_status::mode], static_cast<double>(bp::GatewayMode::offline));
}

TEST(Health, EventsLatchForOneSecondAndBusOffHoldsUntilRestart) {
  bg::Health h;
  const bc::Faults none;
  h.overrun(2, 10.0);
  h.bus_error(true, false, 10.0);
  EXPECT_TRUE(h.fault_flags(none, 10.5) & bp::fault_overrun);
  EXPECT_FALSE(h.fault_flags(none, 11.0) & bp::fault_overrun);
  EXPECT_TRUE(h.fault_flags(none, 20.0) & bp::fault_bus_off);
  h.bus_error(false, true, 20.0);
  EXPECT_FALSE(h.fault_flags(none, 20.0) & bp::fault_bus_off);
  EXPECT_EQ(h.counters().overruns, 2u);
  EXPECT_EQ(h.counters().bus_offs, 1u);
  h.interface_down();
  EXPECT_TRUE(h.fault_flags(none, 30.0) & bp::fault_interface_down);
  h.interface_up(true);
  EXPECT_EQ(h.fault_flags(none, 30.0) & bp::fault_interface_down, 0);
  EXPECT_EQ(h.counters().restarts, 1u);
}

TEST(Gateway, APeriodAllocatesNothing) {
  Train train;
  bg::Gateway gateway(train.config, {});
  train.send_to(gateway, 0);
  gateway.step(0);
  const long before = brake::runtime::heap_allocations;
  double now = 0;
  for (int k = 0; k < 10000; ++k, now += kPeriod) {
    for (int s = 0; s < 10; ++s) train.model.step(train.bus.targets(now));
    train.send_to(gateway, now);
    for (const auto& f : gateway.step(now)) train.bus.receive(f, now);
  }
  EXPECT_EQ(brake::runtime::heap_allocations - before, 0);
}

TEST(TrainBus, BogieUnitsGoToBackupWhenTargetsAreOlderThan25ms) {
  Train train;
  bg::Gateway gateway(train.config, {});
  train.send_to(gateway, 0);
  for (const auto& f : gateway.step(0)) train.bus.receive(f, 0);
  EXPECT_TRUE(train.bus.targets(0.025).fresh);
  EXPECT_FALSE(train.bus.targets(0.026).fresh);
  train.model.step(train.bus.targets(0.026));
  EXPECT_TRUE(train.model.bogie_readings()[0].backup_active);
  // The feedback frame says so.
  const auto frames = train.bus.frames(train.model, true);
  EXPECT_EQ(decode(frames[1]).values[bp::bogie_feedback::backup_active], 1);
}

TEST(Gateway, AGatewayRestartedMidBrakeTakesTheLoopBackWithoutReleasingTheBrake) {
  // As systemd restarts a killed daemon: 0.5 s without a gateway at 6 s (the
  // bogie units brake on their local backup), then a new one, whose first
  // period comes before it has heard the train. Started from nothing, its
  // jerk and pressure rate limits would first release the cylinders (there:
  // 1.03 down to 0.73 m/s^2).
  Train train;
  std::optional<bg::Gateway> gateway(std::in_place, train.config, bg::Timeouts{});
  const long kSteps = std::lround(kPeriod / bpl::TrainModel::kStep);
  const std::size_t bogies = train.config.train.bogie_count();
  double restart_s = 0, at_restart = 0, least_after = 1e9;
  std::array<double, bp::kMaxBogies> pressure_at_restart{}, least_pressure_after{};
  least_pressure_after.fill(1e9);
  for (long step = 0; train.model.time_s() < 12; ++step) {
    const double now = train.model.time_s();
    if (step % kSteps == 0 && (now < 6.0 || now >= 6.5)) {
      if (now >= 6.5 && restart_s == 0) {
        restart_s = now;
        at_restart = train.model.decel_mps2();
        for (std::size_t b = 0; b < bogies; ++b) pressure_at_restart[b] = train.model.cylinder_pressure_pa(b);
        gateway.emplace(train.config, bg::Timeouts{});
        for (const auto& f : gateway->step(now))
          EXPECT_NE(decode(f).message->kind, bp::MessageKind::car_target) << "no target before every cylinder is read";
      } else {
        train.send_to(*gateway, now);
        for (const auto& f : gateway->step(now)) train.bus.receive(f, now);
      }
    }
    if (restart_s > 0 && now < restart_s + 3) {
      least_after = std::min(least_after, train.model.decel_mps2());
      for (std::size_t b = 0; b < bogies; ++b)
        least_pressure_after[b] = std::min(least_pressure_after[b], train.model.cylinder_pressure_pa(b));
    }
    train.model.step(train.bus.targets(now));
  }
  ASSERT_GT(restart_s, 0);
  EXPECT_GT(least_after, 0.95 * at_restart) << "decelerating at " << at_restart << " m/s^2 on backup";
  for (std::size_t b = 0; b < bogies; ++b)
    EXPECT_GT(least_pressure_after[b], 0.9 * pressure_at_restart[b]) << "bogie " << b + 1;
  EXPECT_FALSE(gateway->outputs().status.faults.bogie_fault) << "its cylinders were where they were read";
}

// Hot standby in lockstep: two gateways hear the train and each other (a
// socket never hears its own frames), B 3 ms after A in the period.
namespace {

struct TwoGateways {
  TwoGateways() = default;
  TwoGateways(bpl::Scenario s, bc::Mode mode) : train(std::move(s), mode) {}
  Train train;
  bg::Gateway a{train.config, {}, {true, 0, 2, 2, 0.1}};
  bg::Gateway b{train.config, {}, {true, 1, 1, 2, 0.1}};
  double a_dies_s = 1e9;
  double b_deaf_from_s = -1, b_deaf_until_s = -1;  // b's bus down: it hears and sends nothing
  std::uint16_t b_failed_bogies = 0;               // every bogie b's supervision ever failed
  // Per period: who sent CarTarget; and at the takeover the targets either side of it.
  int periods_both = 0, periods_none = 0, periods_backup = 0;
  double last_a_target_s = -1, first_b_target_s = -1;
  std::array<double, bp::kMaxBogies> last_a_targets{}, first_b_targets{};

  void run() {
    const long kSteps = std::lround(kPeriod / bpl::TrainModel::kStep);
    for (long step = 0; !train.model.finished() && train.model.time_s() < 120; ++step) {
      const double now = train.model.time_s();
      const long in_period = step % kSteps;
      const bool a_alive = now < a_dies_s;
      const bool b_on_bus = now < b_deaf_from_s || now >= b_deaf_until_s;
      if (in_period == 0) {
        for (const auto& f : train.bus.frames(train.model, true)) {
          if (a_alive) a.receive(f, now);
          if (b_on_bus) b.receive(f, now);
        }
        if (a_alive) {
          bool sent = false;
          for (const auto& f : a.step(now)) {
            if (b_on_bus) b.receive(f, now);
            train.bus.receive(f, now);
            if (const auto d = decode(f); d.message->kind == bp::MessageKind::car_target) {
              sent = true;
              last_a_target_s = now;
              last_a_targets[2 * d.instance] = d.values[bp::car_target::bogie1_target_pressure];
              last_a_targets[2 * d.instance + 1] = d.values[bp::car_target::bogie2_target_pressure];
            }
          }
          a_sent_ = sent;
        } else {
          a_sent_ = false;
        }
      }
      if (in_period == 3) {
        bool b_sent = false;
        const auto b_frames = b.step(now);
        b_failed_bogies |= b.outputs().status.failed_bogies;
        for (const auto& f : b_on_bus ? b_frames : std::span<const bp::Frame>{}) {
          if (a_alive) a.receive(f, now);
          train.bus.receive(f, now);
          if (const auto d = decode(f); d.message->kind == bp::MessageKind::car_target) {
            b_sent = true;
            if (first_b_target_s < 0) {
              first_b_target_s = now;
              first_b_targets[2 * d.instance] = d.values[bp::car_target::bogie1_target_pressure];
              first_b_targets[2 * d.instance + 1] = d.values[bp::car_target::bogie2_target_pressure];
            } else if (now == first_b_target_s) {
              first_b_targets[2 * d.instance] = d.values[bp::car_target::bogie1_target_pressure];
              first_b_targets[2 * d.instance + 1] = d.values[bp::car_target::bogie2_target_pressure];
            }
          }
        }
        if (now > 0.2) {  // after the listen time
          periods_both += a_sent_ && b_sent;
          periods_none += !a_sent_ && !b_sent;
        }
      }
      const auto targets = train.bus.targets(now);
      periods_backup += in_period == 0 && !targets.fresh && now > 0.2;
      train.model.step(targets);
    }
  }

 private:
  bool a_sent_ = false;
};

}  // namespace

TEST(HotStandby, OneMasterWhileBothRunAndTheStandbyTakesOverBumplesslyWhenItDies) {
  TwoGateways both;
  both.run();
  EXPECT_EQ(both.periods_both, 0);
  EXPECT_EQ(both.periods_none, 0);
  EXPECT_EQ(both.b.redundancy().role(), bg::Role::standby);
  EXPECT_EQ(both.a.redundancy().role(), bg::Role::master) << "the higher priority";
  EXPECT_LT(both.first_b_target_s, 0) << "the standby never sent a target";
  EXPECT_EQ(both.b_failed_bogies, 0) << "it judges the bogies by the targets they follow, the master's";
  ASSERT_TRUE(both.train.model.finished());

  TwoGateways killed;
  killed.a_dies_s = 8.0;  // mid-brake
  killed.run();
  ASSERT_TRUE(killed.train.model.finished());
  EXPECT_EQ(killed.b.redundancy().role(), bg::Role::master);
  // Within the takeover time plus one period of doubt, and before the bogie
  // units' 25 ms: no period on backup.
  const double gap_s = killed.first_b_target_s - killed.last_a_target_s;
  EXPECT_GT(gap_s, 2 * kPeriod);
  EXPECT_LE(gap_s, 3 * kPeriod);
  EXPECT_EQ(killed.periods_backup, 0);
  EXPECT_EQ(killed.periods_both, 0);
  EXPECT_EQ(killed.train.bus.rejected_frames(), 0u) << "the alive counters went on from the master's";
  // Bumpless: no target moved by more than the rate limit over the gap.
  const double rate_step = killed.train.config.train.pressure_rate_limit_pa_per_s * kPeriod;
  for (std::size_t i = 0; i < killed.train.config.train.bogie_count(); ++i)
    EXPECT_LE(std::abs(killed.first_b_targets[i] - killed.last_a_targets[i]), rate_step + 1000) << "bogie " << i + 1;
  // And the stop is the stop without the failure.
  EXPECT_NEAR(killed.train.model.stop_position_m(), both.train.model.stop_position_m(),
              0.01 * both.train.model.stop_position_m());
}

TEST(HotStandby, AStandbyWhoseBusWasDownForASecondMidBrakeStaysStandbyAndFailsNoBogie) {
  // Decel mode on friction 0.5: the correction is large, and the standby's
  // own restarts from nominal after the gap.
  bpl::Scenario friction;
  friction.friction_preset = false;
  friction.friction_at_zero = 0.5;
  TwoGateways down(friction, bc::Mode::decel);
  down.b_deaf_from_s = 6.0;
  down.b_deaf_until_s = 7.0;
  down.run();
  ASSERT_TRUE(down.train.model.finished());
  EXPECT_LT(down.first_b_target_s, 0) << "it never took over";
  EXPECT_EQ(down.b.redundancy().role(), bg::Role::standby);
  EXPECT_EQ(down.periods_backup, 0);
  // Its own controller ran on stale inputs for the gap (degraded to nominal),
  // yet the bogies followed the master's targets all along.
  EXPECT_EQ(down.b_failed_bogies, 0);
  EXPECT_FALSE(down.b.outputs().status.faults.bogie_fault);
}

TEST(HotStandby, AStandbyDeafWhileTheTargetsMoveJudgesTheBogiesFromTheirReadingsWhenItHearsAgain) {
  // While its bus is down the standby knows neither the master's targets nor
  // the cylinders' pressures. Through the build-up, and in decel mode on
  // friction 0.5 when the correction comes in at 4 s, they move by hundreds of kPa.
  bpl::Scenario friction;
  friction.friction_preset = false;
  friction.friction_at_zero = 0.5;
  friction.initial_speed_mps = 60 / 3.6;
  for (const double from_s : {0.3, 0.6, 1.0, 1.4, 2.0, 3.5, 4.0}) {
    TwoGateways down(friction, bc::Mode::decel);
    down.b_deaf_from_s = from_s;
    down.b_deaf_until_s = from_s + 1.0;
    down.run();
    ASSERT_TRUE(down.train.model.finished());
    EXPECT_EQ(down.b.redundancy().role(), bg::Role::standby);
    EXPECT_EQ(down.b_failed_bogies, 0) << "deaf from " << from_s << " s";
  }
}
