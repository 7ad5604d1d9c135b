#pragma once
// brakectl monitor: the train as the bus shows it, a view refreshed every
// `every_s` of bus time. On a terminal each view replaces the last (plain
// ANSI, works over ssh); otherwise views follow one another as text.
#include <string>

namespace brakectl {

// From `interface` when given, otherwise from the candump -L stream in `file`
// ('-' or empty: stdin). 0, or 2 when the source cannot be opened.
int monitor(const std::string& interface, const std::string& file, double every_s);

}  // namespace brakectl
