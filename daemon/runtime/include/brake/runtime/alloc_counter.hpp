#pragma once
// Counts the heap allocations of each thread: linking the brake_alloc_counter
// object library replaces the global operator new. The daemon reports the
// count of its running loop (its helper threads, which may allocate, are not
// in it), tests assert a hot path allocates nothing. The cost is one
// thread-local increment per allocation.
namespace brake::runtime {
extern thread_local long heap_allocations;
}
