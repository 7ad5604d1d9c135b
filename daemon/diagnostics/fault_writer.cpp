#include "brake/diagnostics/fault_writer.hpp"

namespace brake::diagnostics {

FaultWriter::FaultWriter(FaultStore& store, std::chrono::milliseconds min_interval)
    : store_(store), min_interval_(min_interval), thread_([this] { run(); }) {}

FaultWriter::~FaultWriter() {
  stop_.store(true);
  thread_.join();
}

void FaultWriter::run() {
  using clock = std::chrono::steady_clock;
  auto next_save = clock::now();
  // The newest image taken is not on disk yet: new, or its save failed (a
  // full disk), so it is saved again at the next interval without waiting
  // for another change.
  bool unsaved = false;
  for (;;) {
    const bool stopping = stop_.load();
    if (stopping || clock::now() >= next_save) {
      unsaved |= latest_.take();
      if (unsaved) {
        const int err = store_.save(latest_.latest());
        last_error_.store(err, std::memory_order_relaxed);
        if (!err) saves_.fetch_add(1, std::memory_order_relaxed);
        unsaved = err != 0;
        next_save = clock::now() + min_interval_;
      }
    }
    if (stopping) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace brake::diagnostics
