#include "brake/proto/busload.hpp"

#include <array>
#include <cstdint>

#include "brake/proto/catalogue.hpp"

namespace brake::proto {

unsigned frame_bits(const Frame& f) noexcept {
  // The stuffed part, one bit per entry: SOF, arbitration, control, data, CRC.
  std::array<std::uint8_t, 1 + 32 + 6 + 64 + 15> bits{};
  std::size_t n = 0;
  auto put = [&](std::uint32_t value, unsigned width) {
    for (unsigned i = width; i-- > 0;) bits[n++] = static_cast<std::uint8_t>((value >> i) & 1u);
  };
  put(0, 1);  // SOF (dominant)
  if (f.extended) {
    put(f.id >> 18, 11);
    put(0b11, 2);  // SRR, IDE (recessive)
    put(f.id & 0x3FFFF, 18);
    put(0, 3);     // RTR, r1, r0
  } else {
    put(f.id, 11);
    put(0, 3);  // RTR, IDE, r0
  }
  const unsigned len = f.len > 8 ? 8 : f.len;
  put(len, 4);
  for (unsigned i = 0; i < len; ++i) put(f.data[i], 8);
  // CRC-15 (x^15 + x^14 + x^10 + x^8 + x^7 + x^4 + x^3 + 1) of everything before it.
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool feedback = ((crc >> 14) & 1u) != bits[i];
    crc = (crc << 1) & 0x7FFF;
    if (feedback) crc ^= 0x4599;
  }
  put(crc, 15);
  // After five equal bits the sender inserts one of the other value, which counts towards the next five.
  unsigned stuffed = 0, run = 0;
  std::uint8_t last = 2;
  for (std::size_t i = 0; i < n; ++i) {
    run = bits[i] == last ? run + 1 : 1;
    last = bits[i];
    if (run == 5) {
      ++stuffed;
      last = static_cast<std::uint8_t>(!last);
      run = 1;
    }
  }
  return static_cast<unsigned>(n) + stuffed + 3 + 7 + 3;
}

Busload periodic_busload(std::size_t cars, std::size_t motor_cars, double period_s, double bitrate) {
  const double frame_bits = worst_case_frame_bits(false, kFrameLength);
  auto direction = [&](std::size_t frames) {
    Direction d;
    d.frames_per_period = frames;
    d.bits_per_second = static_cast<double>(frames) * frame_bits / period_s;
    d.load = d.bits_per_second / bitrate;
    return d;
  };
  Busload b;
  b.to_gateway = direction(1 + cars * kBogiesPerCar + motor_cars);
  b.from_gateway = direction(cars + 3);  // CarTarget per car, GatewayStatus, GatewayHealth, GatewaySupervision
  b.total = direction(b.to_gateway.frames_per_period + b.from_gateway.frames_per_period);
  return b;
}

}  // namespace brake::proto
