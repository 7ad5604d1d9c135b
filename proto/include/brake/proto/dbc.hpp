#pragma once
#include <string>

namespace brake::proto {

// proto/brake.dbc, generated from the catalogue (brakectl dbc).
std::string make_dbc();

}  // namespace brake::proto
