// The lockstep's bus: ideal as vcan, or frames in arbitration order, each
// taking its stuffed length at the bitrate.
#include <gtest/gtest.h>

#include <vector>

#include "brake/plant/can_bus_timing.hpp"
#include "brake/proto/busload.hpp"

namespace bpl = brake::plant;
namespace bp = brake::proto;
using To = bpl::CanBusTiming::To;

namespace {

bp::Frame frame(std::uint32_t id) {
  bp::Frame f;
  f.id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(id * 7 + i * 31);
  return f;
}

struct Arrival {
  std::uint32_t id;
  To to;
  double at_s;
};

std::vector<Arrival> deliver(bpl::CanBusTiming& bus, double until_s) {
  std::vector<Arrival> out;
  bus.deliver(until_s, [&](const bp::Frame& f, To to, double at_s) { out.push_back({f.id, to, at_s}); });
  return out;
}

}  // namespace

TEST(CanBusTiming, IdealDeliversEveryFrameAsItIsSentInTheOrderSent) {
  bpl::CanBusTiming bus;
  for (std::uint32_t id : {0x100u, 0x200u, 0x201u}) bus.send(frame(id), To::gateway, 1.0);
  const auto a = deliver(bus, 1.0);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(a[i].at_s, 1.0);
  EXPECT_EQ(a[0].id, 0x100u);
  EXPECT_EQ(a[2].id, 0x201u);
}

TEST(CanBusTiming, AtABitrateFramesFollowOneAnotherInArbitrationOrder) {
  const double bitrate = 500e3;
  bpl::CanBusTiming bus(bitrate);
  // Sent in the wrong order at once: the lowest ID goes first.
  for (std::uint32_t id : {0x400u, 0x200u, 0x100u}) bus.send(frame(id), To::train, 0.0);
  EXPECT_TRUE(deliver(bus, 0.0).empty());
  const auto a = deliver(bus, 1.0);
  ASSERT_EQ(a.size(), 3u);
  double t = 0;
  for (const auto& [id, expected] : {std::pair{0u, 0x100u}, std::pair{1u, 0x200u}, std::pair{2u, 0x400u}}) {
    EXPECT_EQ(a[id].id, expected);
    t += bp::frame_bits(frame(expected)) / bitrate;
    EXPECT_DOUBLE_EQ(a[id].at_s, t);
  }
}

TEST(CanBusTiming, AFrameOnTheWireIsNotPreemptedButALowerIdWinsTheNextSlot) {
  const double bitrate = 1e6;
  bpl::CanBusTiming bus(bitrate);
  bus.send(frame(0x500), To::train, 0.0);
  bus.send(frame(0x501), To::train, 0.0);
  // 0x200 arrives while 0x500 is on the wire: it waits for it, then beats 0x501.
  bus.send(frame(0x200), To::gateway, 50e-6);
  const auto a = deliver(bus, 1.0);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].id, 0x500u);
  EXPECT_EQ(a[1].id, 0x200u);
  EXPECT_EQ(a[1].to, To::gateway);
  EXPECT_DOUBLE_EQ(a[1].at_s, (bp::frame_bits(frame(0x500)) + bp::frame_bits(frame(0x200))) / bitrate);
  EXPECT_EQ(a[2].id, 0x501u);
  // An idle bus starts a frame when it is sent.
  bus.send(frame(0x300), To::gateway, 2.0);
  const auto b = deliver(bus, 3.0);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_DOUBLE_EQ(b[0].at_s, 2.0 + bp::frame_bits(frame(0x300)) / bitrate);
}

TEST(CanBusTiming, ABusThatCannotKeepUpDropsWhatDoesNotFitAndCountsIt) {
  bpl::CanBusTiming bus(10e3);
  for (std::size_t i = 0; i < bpl::CanBusTiming::kCapacity + 5; ++i) bus.send(frame(0x200), To::gateway, 0.0);
  EXPECT_EQ(bus.dropped(), 5u);
  EXPECT_EQ(deliver(bus, 1e9).size(), bpl::CanBusTiming::kCapacity);
}
