#pragma once
// Trains of 1 to 8 cars for the benchmarks: the paper's motor car and
// trailer, alternating from the cab.
#include "brake/control/train_config.hpp"

namespace brake::bench {

inline control::Config train_of(std::size_t cars) {
  auto config = control::paper_test_train();
  const auto motor = config.train.cars[0], trailer = config.train.cars[1];
  config.train.car_count = cars;
  for (std::size_t c = 0; c < cars; ++c) config.train.cars[c] = (c % 2 == 0) ? motor : trailer;
  return config;
}

}  // namespace brake::bench
