#pragma once
// Counts heap allocations of the whole test binary (operator new is replaced
// in alloc_counter.cpp), so a test can assert that a hot path allocates nothing.
#include <atomic>

namespace brake::test {
extern std::atomic<long> heap_allocations;
}
