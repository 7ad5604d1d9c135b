#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "brake/proto/codec.hpp"

namespace bp = brake::proto;

namespace {

std::array<double, bp::kMaxSignals> midrange(const bp::MessageSpec& m) {
  std::array<double, bp::kMaxSignals> v{};
  for (std::size_t i = 0; i < m.signals.size(); ++i) v[i] = m.signals[i].minimum;
  return v;
}

bp::Decoded round_trip(const bp::MessageSpec& m, std::size_t instance, const std::array<double, bp::kMaxSignals>& v,
                       std::uint8_t counter = 5) {
  bp::Frame f;
  const auto r = bp::pack(m, instance, counter, std::span(v.data(), m.signals.size()), f);
  EXPECT_TRUE(r.ok) << m.name;
  bp::Decoded d;
  EXPECT_EQ(bp::unpack(f, d), bp::FrameError::none) << m.name;
  EXPECT_EQ(d.message, &m);
  EXPECT_EQ(d.instance, instance);
  EXPECT_EQ(d.counter, counter);
  return d;
}

}  // namespace

// Every signal at its minimum, its maximum and one resolution step above the
// minimum comes back within half a step; the other signals stay untouched.
TEST(Codec, EverySignalRoundTripsAtMinMaxAndOneStep) {
  for (const auto& m : bp::kCatalogue) {
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const auto& s = m.signals[i];
      for (double value : {s.minimum, s.maximum, s.minimum + s.factor}) {
        auto v = midrange(m);
        v[i] = value;
        const auto d = round_trip(m, m.instances() - 1, v);
        EXPECT_NEAR(d.values[i], value, 0.5 * s.factor + 1e-9) << m.name << "." << s.name << " = " << value;
        for (std::size_t k = 0; k < m.signals.size(); ++k) {
          if (k == i) continue;
          EXPECT_NEAR(d.values[k], v[k], 0.5 * m.signals[k].factor + 1e-9) << m.name << "." << s.name;
        }
      }
    }
  }
}

TEST(Codec, ValuesOutOfRangeNanAndInfAreNotPacked) {
  const auto& m = bp::spec(bp::MessageKind::car_target);
  for (double bad : {-1.0, 1000e3 + 1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto v = midrange(m);
    v[bp::car_target::bogie2_target_pressure] = bad;
    bp::Frame f;
    const auto r = bp::pack(m, 0, 0, std::span(v.data(), m.signals.size()), f);
    EXPECT_FALSE(r.ok) << bad;
    EXPECT_EQ(r.bad_signal, bp::car_target::bogie2_target_pressure);
  }
}

TEST(Codec, InstancesAreAddressedInTheId) {
  const auto& m = bp::spec(bp::MessageKind::bogie_feedback);
  auto v = midrange(m);
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, bp::bogie_instance(2, 1), 0, std::span(v.data(), m.signals.size()), f).ok);
  EXPECT_EQ(f.id, 0x205u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(bp::spec(bp::MessageKind::ed_feedback).id(7), 0x307u);
}

TEST(Codec, CorruptedByteFailsCrc) {
  const auto& m = bp::spec(bp::MessageKind::brake_command);
  auto v = midrange(m);
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, 0, 1, std::span(v.data(), m.signals.size()), f).ok);
  for (std::size_t byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto g = f;
      g.data[byte] = static_cast<std::uint8_t>(g.data[byte] ^ (1 << bit));
      bp::Decoded d;
      EXPECT_EQ(bp::unpack(g, d), bp::FrameError::crc) << byte << ":" << bit;
    }
  }
}

TEST(Codec, SameBytesUnderAnotherIdFailCrc) {
  // The data ID is in the CRC: a frame replayed under another node's ID is caught.
  const auto& m = bp::spec(bp::MessageKind::bogie_feedback);
  auto v = midrange(m);
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, 0, 1, std::span(v.data(), m.signals.size()), f).ok);
  f.id += 1;
  bp::Decoded d;
  EXPECT_EQ(bp::unpack(f, d), bp::FrameError::crc);
}

TEST(Codec, WrongLengthUnknownIdAndExtendedIdAreRejected) {
  const auto& m = bp::spec(bp::MessageKind::brake_command);
  auto v = midrange(m);
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, 0, 1, std::span(v.data(), m.signals.size()), f).ok);
  bp::Decoded d;
  auto short_frame = f;
  short_frame.len = 7;
  EXPECT_EQ(bp::unpack(short_frame, d), bp::FrameError::length);
  auto other = f;
  other.id = 0x123;
  EXPECT_EQ(bp::unpack(other, d), bp::FrameError::unknown_id);
  auto ext = f;
  ext.extended = true;
  EXPECT_EQ(bp::unpack(ext, d), bp::FrameError::unknown_id);
}

// Every ID of the catalogue maps to its message and instance, and nothing else does.
TEST(Catalogue, EveryStandardIdFindsItsMessageOrNone) {
  std::size_t ours = 0;
  for (std::uint32_t id = 0; id < 0x800; ++id) {
    const auto address = bp::find_address(id, false);
    if (!address) continue;
    ++ours;
    EXPECT_EQ(address->message->id(address->instance), id);
    EXPECT_LT(address->instance, address->message->instances());
    EXPECT_FALSE(bp::find_address(id, true)) << id;
  }
  // command, feedback, ED, targets, and status, health, supervision per gateway node
  EXPECT_EQ(ours, 1 + bp::kMaxBogies + 2 * bp::kMaxCars + 3 * bp::kMaxGatewayNodes);
  EXPECT_EQ(bp::find_address(0x50A, false)->message->kind, bp::MessageKind::gateway_supervision);
  EXPECT_EQ(bp::find_address(0x50A, false)->instance, 1);
  EXPECT_FALSE(bp::find_address(0x50B, false));
  EXPECT_EQ(bp::find_address(0x200 + bp::kMaxBogies - 1, false)->instance, bp::kMaxBogies - 1);
  EXPECT_FALSE(bp::find_address(0x200 + bp::kMaxBogies, false));
  EXPECT_FALSE(bp::find_address(0x503, false));
  EXPECT_FALSE(bp::find_address(0x900, false));
  EXPECT_FALSE(bp::find_address(0xFFFFFFFF, false));
}

TEST(Codec, RawValueBeyondThePhysicalRangeIsOutOfRange) {
  // brake_mode has 3 bits (0..7) but only 0..4 are defined.
  const auto& m = bp::spec(bp::MessageKind::brake_command);
  auto v = midrange(m);
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, 0, 1, std::span(v.data(), m.signals.size()), f).ok);
  bp::set_bits(f.data, 12, 3, 7);
  f.data[0] = bp::e2e_crc(f.id, f.data);
  bp::Decoded d;
  EXPECT_EQ(bp::unpack(f, d), bp::FrameError::out_of_range);
  EXPECT_EQ(d.bad_signal, bp::brake_command::brake_mode);
}

TEST(Codec, LayoutIsIntelByteOrder) {
  std::array<std::uint8_t, 8> data{};
  bp::set_bits(data, 12, 15, 0x1234);
  EXPECT_EQ(data[1], 0x40);  // low nibble of byte 1 is the counter
  EXPECT_EQ(data[2], 0x23);
  EXPECT_EQ(data[3], 0x01);
  EXPECT_EQ(bp::get_bits(data, 12, 15), 0x1234u);
}
