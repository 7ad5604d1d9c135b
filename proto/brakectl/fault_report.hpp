#pragma once
// brakectl dtc: the fault memory file as depot staff read it.
#include <string>

namespace brakectl {

// Prints the records of the fault memory FILE; 0, or 1 when the file cannot be
// read or is refused (the reason on stderr).
int print_fault_memory(const std::string& file, bool json);

}  // namespace brakectl
