#pragma once
// Pack and unpack between physical values (SI, double) and frames. No heap,
// no exceptions: every rejection is a value saying why.
#include <array>
#include <cstdint>
#include <span>

#include "brake/proto/catalogue.hpp"
#include "brake/proto/frame.hpp"

namespace brake::proto {

enum class FrameError : std::uint8_t {
  none,
  unknown_id,
  length,        // DLC is not 8
  crc,           // E2E CRC mismatch
  out_of_range,  // a signal decodes outside its physical range
};
std::string_view to_string(FrameError error) noexcept;

struct Decoded {
  const MessageSpec* message = nullptr;
  std::uint8_t instance = 0;
  std::uint8_t counter = 0;
  std::array<double, kMaxSignals> values{};
  std::size_t bad_signal = 0;  // valid when unpack returned out_of_range
};

// Checks ID, length, CRC and ranges; the counter verdict needs sender state: E2eChecker.
FrameError unpack(const Frame& frame, Decoded& out) noexcept;

struct PackResult {
  bool ok;
  std::size_t bad_signal;  // the first value that is NaN, infinite or out of range
};
// values.size() must equal the message's signal count. Values are rounded to
// the signal's resolution; nothing outside [minimum, maximum] is packed.
PackResult pack(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                std::span<const double> values, Frame& out) noexcept;

// `value` brought into the signal's range; NaN becomes the in-range value nearest 0.
double saturate(const SignalSpec& signal, double value) noexcept;
// pack() after saturating every value: for senders whose values come from
// sensors, models or the controller, where a value the wire cannot carry must
// become the nearest one it can (a clamped pressure), never a lost frame.
// Only a wrong value count or instance fails, and then `out` is unchanged.
PackResult pack_saturated(const MessageSpec& message, std::size_t instance, std::uint8_t counter,
                          std::span<const double> values, Frame& out) noexcept;

// A sender's next frame: pack_saturated() with the sender's alive counter, which then advances.
Frame pack_next(const MessageSpec& message, std::size_t instance, std::uint8_t& counter,
                std::span<const double> values) noexcept;

// The CRC a frame with this ID and payload must carry in byte 0.
std::uint8_t e2e_crc(std::uint32_t id, const std::array<std::uint8_t, 8>& data) noexcept;

// Raw bit access, Intel byte order.
std::uint64_t get_bits(const std::array<std::uint8_t, 8>& data, unsigned start, unsigned length) noexcept;
void set_bits(std::array<std::uint8_t, 8>& data, unsigned start, unsigned length, std::uint64_t value) noexcept;

}  // namespace brake::proto
