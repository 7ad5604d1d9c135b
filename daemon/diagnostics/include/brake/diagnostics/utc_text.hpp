#pragma once
// Wall time as depot staff read it: "2026-12-15T21:53:22Z", or compact for
// file names, "20261215T215322Z". Whole seconds, UTC.
#include <string>

namespace brake::diagnostics {

std::string utc_text(double wall_s, bool compact = false);

}  // namespace brake::diagnostics
