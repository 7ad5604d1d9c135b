#pragma once
// Per-sender alive-counter check (AUTOSAR E2E profile 1 in spirit). A sender
// whose counter repeats is stuck or replayed; one that skips lost frames or
// restarted. Both are rejected; the checker then resynchronises on the
// rejected frame, so one fault costs exactly one frame.
#include <cstdint>
#include <string_view>

namespace brake::proto {

enum class CounterVerdict : std::uint8_t { initial, ok, repeated, skipped };
std::string_view to_string(CounterVerdict verdict) noexcept;
constexpr bool accepted(CounterVerdict v) { return v == CounterVerdict::initial || v == CounterVerdict::ok; }

class CounterChecker {
 public:
  CounterChecker() noexcept = default;
  explicit CounterChecker(std::uint8_t max_delta) noexcept : max_delta_(max_delta) {}
  CounterVerdict check(std::uint8_t counter) noexcept;
  // After a timeout the next frame is accepted as a fresh start.
  void reset() noexcept { synced_ = false; }

 private:
  std::uint8_t max_delta_ = 1;
  std::uint8_t last_ = 0;
  bool synced_ = false;
};

}  // namespace brake::proto
