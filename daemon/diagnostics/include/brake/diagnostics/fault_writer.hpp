#pragma once
// Writes the fault memory off the real-time path: the loop publishes the
// latest image into a triple buffer, and a thread of normal priority saves it at
// most once per `min_interval`, always the newest, and once more when it stops.
// A save that failed is tried again every interval until one succeeds.
#include <atomic>
#include <chrono>
#include <thread>

#include "brake/diagnostics/fault_store.hpp"
#include "brake/runtime/triple_buffer.hpp"

namespace brake::diagnostics {

class FaultWriter {
 public:
  FaultWriter(FaultStore& store, std::chrono::milliseconds min_interval);
  ~FaultWriter();  // saves what was published last, then joins
  FaultWriter(const FaultWriter&) = delete;
  FaultWriter& operator=(const FaultWriter&) = delete;

  // From the loop.
  void publish(const FaultImage& image) noexcept { latest_.publish(image); }
  // The errno of the last save (0: it succeeded), and how many saves succeeded.
  int last_error() const noexcept { return last_error_.load(std::memory_order_relaxed); }
  std::uint64_t saves() const noexcept { return saves_.load(std::memory_order_relaxed); }

 private:
  void run();

  FaultStore& store_;
  std::chrono::milliseconds min_interval_;
  runtime::TripleBuffer<FaultImage> latest_;
  std::atomic<bool> stop_{false};
  std::atomic<int> last_error_{0};
  std::atomic<std::uint64_t> saves_{0};
  std::thread thread_;
};

}  // namespace brake::diagnostics
