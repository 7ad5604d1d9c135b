#include "brake/proto/busload.hpp"

#include "brake/proto/catalogue.hpp"

namespace brake::proto {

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
  b.from_gateway = direction(cars + 2);
  b.total = direction(b.to_gateway.frames_per_period + b.from_gateway.frames_per_period);
  return b;
}

}  // namespace brake::proto
