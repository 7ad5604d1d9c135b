#pragma once
// Real-time set-up of the calling thread: SCHED_FIFO priority, CPU affinity,
// locked memory. What the system refuses (no CAP_SYS_NICE or RLIMIT_RTPRIO,
// a CPU that does not exist, RLIMIT_MEMLOCK too low) is returned as one
// warning each, and the caller runs on without it.
#include <string>
#include <vector>

namespace brake::runtime {

struct RealtimeRequest {
  int priority = 0;         // SCHED_FIFO 1..99; 0 keeps SCHED_OTHER
  int cpu = -1;             // -1: no pinning
  bool lock_memory = false;
};

std::vector<std::string> apply_realtime(const RealtimeRequest& request);

// Before the helper threads start: they get 256 KiB stacks and share the main
// malloc arena, so that mlockall locks what the process uses, not 8 MiB of
// stack and a 64 MiB arena reservation per thread (which RLIMIT_MEMLOCK
// counts and refuses).
void prepare_helper_threads() noexcept;

}  // namespace brake::runtime
