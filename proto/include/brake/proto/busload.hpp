#pragma once
// Worst-case bus load of the periodic frame set, counted as can-utils
// canframelen does in its worst-case mode: 55 + 10*len bits for a standard
// frame, 80 + 10*len for an extended one (stuff bits included).
#include <cstddef>

#include "brake/proto/frame.hpp"

namespace brake::proto {

constexpr unsigned worst_case_frame_bits(bool extended, unsigned len) { return (extended ? 80u : 55u) + 10u * len; }
// The bits this data frame takes on the wire, stuff bits of its own content
// included (canframelen's exact mode): SOF to the CRC stuffed, then CRC
// delimiter, ACK, ACK delimiter, end of frame and interframe space.
unsigned frame_bits(const Frame& frame) noexcept;

struct Direction {
  std::size_t frames_per_period = 0;
  double bits_per_second = 0;
  double load = 0;  // fraction of the bitrate
};

struct Busload {
  Direction to_gateway;    // command, bogie feedback, ED feedback
  Direction from_gateway;  // car targets, status, health
  Direction total;
};

// cars 1..8, motor_cars <= cars (each motor car sends EdFeedback), period in s, bitrate in bit/s.
Busload periodic_busload(std::size_t cars, std::size_t motor_cars, double period_s, double bitrate);

}  // namespace brake::proto
