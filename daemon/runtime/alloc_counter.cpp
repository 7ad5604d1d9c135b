#include "brake/runtime/alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace brake::runtime {
thread_local long heap_allocations = 0;
}

void* operator new(std::size_t size) {
  ++brake::runtime::heap_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
