#include "brake/proto/codec.hpp"

#include <cmath>

#include "brake/proto/crc8.hpp"

namespace brake::proto {
namespace {

std::uint64_t load_le(const std::array<std::uint8_t, 8>& data) noexcept {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) word = (word << 8) | data[static_cast<std::size_t>(i)];
  return word;
}

void store_le(std::uint64_t word, std::array<std::uint8_t, 8>& data) noexcept {
  for (auto& byte : data) {
    byte = static_cast<std::uint8_t>(word & 0xFF);
    word >>= 8;
  }
}

std::uint64_t mask(unsigned length) noexcept { return length >= 64 ? ~0ull : (1ull << length) - 1; }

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
  const std::array<std::uint8_t, 2> data_id{static_cast<std::uint8_t>(id & 0xFF),
                                            static_cast<std::uint8_t>((id >> 8) & 0xFF)};
  const std::uint8_t crc = crc8_sae_j1850(data_id);
  return crc8_sae_j1850(std::span(data).subspan(1), crc);
}

FrameError unpack(const Frame& frame, Decoded& out) noexcept {
  const auto address = find_address(frame.id, frame.extended);
  if (!address) return FrameError::unknown_id;
  out.message = address->message;
  out.instance = address->instance;
  if (frame.len != kFrameLength) return FrameError::length;
  if (frame.data[0] != e2e_crc(frame.id, frame.data)) return FrameError::crc;
  out.counter = static_cast<std::uint8_t>(get_bits(frame.data, 8, 4));
  const auto& signals = out.message->signals;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const auto& s = signals[i];
    const auto raw = get_bits(frame.data, s.start_bit, s.length);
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

PackResult pack(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                std::span<const double> values, Frame& out) noexcept {
  if (values.size() != message.signals.size() || instance >= message.instances()) return {false, 0};
  Frame frame;
  frame.id = message.id(instance);
  frame.len = kFrameLength;
  set_bits(frame.data, 8, 4, counter % kCounterModulo);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& s = message.signals[i];
    const double value = values[i];
    if (!std::isfinite(value) || value < s.minimum || value > s.maximum) return {false, i};
    const double raw = std::round((value - s.offset) / s.factor);
    const auto raw_clamped = static_cast<std::uint64_t>(std::fmin(std::fmax(raw, 0.0), static_cast<double>(s.raw_max())));
    set_bits(frame.data, s.start_bit, s.length, raw_clamped);
  }
  frame.data[0] = e2e_crc(frame.id, frame.data);
  out = frame;
  return {true, 0};
}

double saturate(const SignalSpec& signal, double value) noexcept {
  if (std::isnan(value)) value = 0;
  return std::fmin(std::fmax(value, signal.minimum), signal.maximum);
}

PackResult pack_saturated(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                          std::span<const double> values, Frame& out) noexcept {
  if (values.size() != message.signals.size()) return {false, 0};
  std::array<double, kMaxSignals> saturated{};
  for (std::size_t i = 0; i < values.size(); ++i) saturated[i] = saturate(message.signals[i], values[i]);
  return pack(message, instance, counter, std::span<const double>(saturated.data(), values.size()), out);
}

Frame pack_next(const MessageSpec& message, std::size_t instance, std::uint8_t& counter,
                std::span<const double> values) noexcept {
  Frame frame;
  pack_saturated(message, instance, counter, values, frame);
  counter = static_cast<std::uint8_t>((counter + 1) % kCounterModulo);
  return frame;
}

}  // namespace brake::proto
