#pragma once
// A classic CAN frame as the protocol sees it: no Linux headers, so the codec
// stays pure and testable anywhere.
#include <array>
#include <cstdint>

namespace brake::proto {

inline constexpr std::uint32_t kStandardIdMask = 0x7FF;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;

struct Frame {
  std::uint32_t id = 0;   // 11 or 29 bits, without flags
  bool extended = false;
  std::uint8_t len = 0;   // 0..8
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const Frame&, const Frame&) = default;
};

}  // namespace brake::proto
