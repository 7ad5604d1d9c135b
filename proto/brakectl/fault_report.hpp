#pragma once
// brakectl dtc: the fault memory file as depot staff read it.
#include <string>

#include "brake/diagnostics/fault_memory.hpp"

namespace brakectl {

// One stored DTC (index into the DTC table) as a person or a JSON reader
// reads it; `monotonic` when the record's monotonic times are known (a file
// has them, UDS does not carry them).
void print_record(std::size_t index, const brake::diagnostics::DtcRecord& record, bool json, bool monotonic);

// Prints the records of the fault memory FILE; 0, or 1 when the file cannot be
// read or is refused (the reason on stderr).
int print_fault_memory(const std::string& file, bool json);

}  // namespace brakectl
