#pragma once
// Seeded Gaussian noise for the sensor models, fast enough for a 1 kHz plant:
// Boost.Random's ziggurat normal distribution (no logarithm on its common
// path) over xoshiro256** (Blackman and Vigna), seeded through splitmix64.
// Neither the standard library nor Boost 1.74 has a generator this fast.
// Deterministic per seed.
#include <boost/random/normal_distribution.hpp>
#include <cstdint>

namespace brake::plant {

// xoshiro256**, as a uniform random bit generator.
class Xoshiro256 {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type{0}; }

  explicit Xoshiro256(std::uint64_t seed) noexcept {
    for (auto& s : state_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }

  result_type operator()() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4]{};
};

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) noexcept : engine_(seed) {}
  // One standard normal sample.
  double operator()() noexcept { return normal_(engine_); }
  // One sample uniform over [0, 1), from the same stream.
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  Xoshiro256 engine_;
  boost::random::normal_distribution<double> normal_;
};

}  // namespace brake::plant
