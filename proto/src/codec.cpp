#include "brake/proto/codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "brake/proto/crc8.hpp"

namespace brake::proto {
namespace {

// The payload as one little-endian word: one load or store on a little-endian
// host (byte stores read back as a word would stall store forwarding).
std::uint64_t load_le(const std::array<std::uint8_t, 8>& data) noexcept {
  std::uint64_t word = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&word, data.data(), sizeof word);
  } else {
    for (std::size_t i = 0; i < 8; ++i) word |= std::uint64_t{data[i]} << (8 * i);
  }
  return word;
}

void store_le(std::uint64_t word, std::array<std::uint8_t, 8>& data) noexcept {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(data.data(), &word, sizeof word);
  } else {
    for (std::size_t i = 0; i < 8; ++i) data[i] = static_cast<std::uint8_t>(word >> (8 * i));
  }
}

std::uint64_t mask(unsigned length) noexcept { return length >= 64 ? ~0ull : (1ull << length) - 1; }

// round() of a value already known to be in [0, raw_max]: half away from zero,
// as std::round, without its library call (x - floor(x) is exact below 2^52).
std::uint64_t round_raw(double x) noexcept {
  const auto whole = static_cast<std::uint64_t>(x);
  return whole + (x - static_cast<double>(whole) >= 0.5);
}

}  // namespace

std::string_view to_string(FrameError error) noexcept {
  switch (error) {
    case FrameError::none: return "ok";
    case FrameError::unknown_id: return "unknown_id";
    case FrameError::length: return "length";
    case FrameError::crc: return "crc";
    case FrameError::out_of_range: return "out_of_range";
  }
  return "?";
}

std::uint64_t get_bits(const std::array<std::uint8_t, 8>& data, unsigned start, unsigned length) noexcept {
  return (load_le(data) >> start) & mask(length);
}

void set_bits(std::array<std::uint8_t, 8>& data, unsigned start, unsigned length, std::uint64_t value) noexcept {
  std::uint64_t word = load_le(data);
  word &= ~(mask(length) << start);
  word |= (value & mask(length)) << start;
  store_le(word, data);
}

std::uint8_t e2e_crc(std::uint32_t id, const std::array<std::uint8_t, 8>& data) noexcept {
  // Data ID (2 bytes) then payload bytes 1..7, in one run of the CRC.
  std::array<std::uint8_t, 9> covered{static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>((id >> 8) & 0xFF)};
  for (std::size_t i = 1; i < data.size(); ++i) covered[i + 1] = data[i];
  return crc8_sae_j1850(covered);
}

FrameError unpack(const Frame& frame, Decoded& out) noexcept {
  const auto address = find_address(frame.id, frame.extended);
  if (!address) return FrameError::unknown_id;
  out.message = address->message;
  out.instance = address->instance;
  if (frame.len != kFrameLength) return FrameError::length;
  if (frame.data[0] != e2e_crc(frame.id, frame.data)) return FrameError::crc;
  const std::uint64_t word = load_le(frame.data);
  out.counter = static_cast<std::uint8_t>((word >> 8) & 0xF);
  const auto& signals = out.message->signals;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const auto& s = signals[i];
    const auto raw = (word >> s.start_bit) & mask(s.length);
    const double value = static_cast<double>(raw) * s.factor + s.offset;
    // Half a resolution step of slack: the range limits are not always on the grid.
    const double slack = 0.5 * s.factor;
    if (value < s.minimum - slack || value > s.maximum + slack) {
      out.bad_signal = i;
      return FrameError::out_of_range;
    }
    out.values[i] = value;
  }
  return FrameError::none;
}

double saturate(const SignalSpec& signal, double value) noexcept {
  if (std::isnan(value)) value = 0;
  return std::clamp(value, signal.minimum, signal.maximum);
}

namespace {

// pack() and pack_saturated() in one pass over the signals: a value out of
// range either fails the frame or becomes the nearest one in range.
template <bool kSaturate>
PackResult encode(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                  std::span<const double> values, Frame& out) noexcept {
  if (values.size() != message.signals.size() || instance >= message.instances()) return {false, 0};
  std::uint64_t word = static_cast<std::uint64_t>(counter % kCounterModulo) << 8;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& s = message.signals[i];
    double value = values[i];
    if constexpr (kSaturate) {
      value = saturate(s, value);
    } else if (!(value >= s.minimum && value <= s.maximum)) {  // also NaN; infinities fail the range
      return {false, i};
    }
    // The range limits need not be on the grid: keep the raw value inside the field.
    const double raw = std::clamp((value - s.offset) * s.raw_per_unit, 0.0, static_cast<double>(s.raw_max()));
    word |= round_raw(raw) << s.start_bit;
  }
  out.id = message.id(instance);
  out.extended = false;
  out.len = kFrameLength;
  store_le(word, out.data);
  out.data[0] = e2e_crc(out.id, out.data);
  return {true, 0};
}

}  // namespace

PackResult pack(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                std::span<const double> values, Frame& out) noexcept {
  return encode<false>(message, instance, counter, values, out);
}

PackResult pack_saturated(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                          std::span<const double> values, Frame& out) noexcept {
  return encode<true>(message, instance, counter, values, out);
}

Frame pack_next(const MessageSpec& message, std::size_t instance, std::uint8_t& counter,
                std::span<const double> values) noexcept {
  Frame frame;
  pack_saturated(message, instance, counter, values, frame);
  counter = static_cast<std::uint8_t>((counter + 1) % kCounterModulo);
  return frame;
}

}  // namespace brake::proto
