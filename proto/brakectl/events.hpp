#pragma once
// brakectl events: the event recordings in a directory, oldest first.
#include <string>

namespace brakectl {

// 0, or 1 when the directory cannot be read.
int list_events(const std::string& directory);

}  // namespace brakectl
