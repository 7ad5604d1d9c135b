#include "brake/runtime/realtime.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace brake::runtime {

void prepare_helper_threads() noexcept {
  mallopt(M_ARENA_MAX, 1);
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return;
  if (pthread_attr_setstacksize(&attr, 256 * 1024) == 0) pthread_setattr_default_np(&attr);
  pthread_attr_destroy(&attr);
}

namespace {

std::string refused(const std::string& what, int err) { return what + " refused (" + std::strerror(err) + "), running without it"; }

// Touch the stack the loop will use, so its pages are resident before the first period.
void prefault_stack() {
  constexpr std::size_t kBytes = 256 * 1024;
  unsigned char stack[kBytes];
  std::memset(stack, 0, kBytes);
  asm volatile("" : : "r"(stack) : "memory");  // keeps the writes
}

}  // namespace

std::vector<std::string> apply_realtime(const RealtimeRequest& request) {
  std::vector<std::string> warnings;
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      warnings.push_back(refused("mlockall (raise LimitMEMLOCK)", errno));
    else
      prefault_stack();
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(request.cpu), &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
      warnings.push_back(refused("CPU affinity to CPU " + std::to_string(request.cpu), errno));
  }
  if (request.priority > 0) {
    sched_param param{};
    param.sched_priority = request.priority;
    if (sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &param) != 0)
      warnings.push_back(refused("SCHED_FIFO priority " + std::to_string(request.priority) + " (raise LimitRTPRIO)", errno));
  }
  return warnings;
}

}  // namespace brake::runtime
