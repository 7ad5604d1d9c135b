#include "brake/diagnostics/fault_writer.hpp"

namespace brake::diagnostics {

FaultWriter::FaultWriter(FaultStore& store, std::chrono::milliseconds min_interval)
    : store_(store), min_interval_(min_interval), thread_([this] { run(); }) {}

FaultWriter::~FaultWriter() {
  stop_.store(true);
  thread_.join();
}

void FaultWriter::publish(const FaultImage& image) noexcept {
  buffers_[back_] = image;
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
}

bool FaultWriter::take() noexcept {
  if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
  return true;
}

void FaultWriter::run() {
  using clock = std::chrono::steady_clock;
  auto next_save = clock::now();
  for (;;) {
    const bool stopping = stop_.load();
    if ((stopping || clock::now() >= next_save) && take()) {
      const int err = store_.save(buffers_[front_]);
      last_error_.store(err, std::memory_order_relaxed);
      if (!err) saves_.fetch_add(1, std::memory_order_relaxed);
      next_save = clock::now() + min_interval_;
    }
    if (stopping) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace brake::diagnostics
