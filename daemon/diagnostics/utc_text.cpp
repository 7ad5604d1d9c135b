#include "brake/diagnostics/utc_text.hpp"

#include <cmath>
#include <ctime>

namespace brake::diagnostics {

std::string utc_text(double wall_s, bool compact) {
  const auto t = static_cast<std::time_t>(std::floor(wall_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, compact ? "%Y%m%dT%H%M%SZ" : "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace brake::diagnostics
