#include <string_view>

#include "brake/proto/catalogue.hpp"
#include "brake/proto/e2e.hpp"

namespace brake::proto {

std::string_view to_string(CounterVerdict verdict) noexcept {
  switch (verdict) {
    case CounterVerdict::initial: return "initial";
    case CounterVerdict::ok: return "ok";
    case CounterVerdict::repeated: return "repeated";
    case CounterVerdict::skipped: return "skipped";
  }
  return "?";
}

CounterVerdict CounterChecker::check(std::uint8_t counter) noexcept {
  counter %= kCounterModulo;
  const bool was_synced = synced_;
  const auto delta = static_cast<std::uint8_t>((counter + kCounterModulo - last_) % kCounterModulo);
  last_ = counter;
  synced_ = true;
  if (!was_synced) return CounterVerdict::initial;
  if (delta == 0) return CounterVerdict::repeated;
  if (delta > max_delta_) return CounterVerdict::skipped;
  return CounterVerdict::ok;
}

}  // namespace brake::proto
