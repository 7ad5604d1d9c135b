#pragma once
// Counts the heap allocations of the whole program: linking the
// brake_alloc_counter object library replaces the global operator new. The
// daemon reports the count of its running loop, tests assert a hot path
// allocates nothing. The cost is one relaxed atomic increment per allocation.
#include <atomic>

namespace brake::runtime {
extern std::atomic<long> heap_allocations;
}
