#pragma once
// The event recorder's shell: a thread of normal priority with its own CAN_RAW
// socket and no filter, so it sees every frame on the bus, the gateway's own
// included, with kernel timestamps, and costs the control loop nothing but an
// atomic store per trigger. A recording is written as a candump -L file
// (DIR/YYYYMMDDTHHMMSSZ-TRIGGER.log, written to a temporary name and renamed);
// beyond max_files or max_bytes the oldest go.
#include <atomic>
#include <string>
#include <thread>

#include "brake/diagnostics/event_recorder.hpp"

namespace brake::diagnostics {

struct BusRecorderConfig {
  double before_s = 20, after_s = 10;
  std::size_t max_files = 20;
  std::uintmax_t max_bytes = 200u << 20;
  double max_frame_rate = 8000;  // frames/s: a full 1 Mbit/s bus; sizes the ring
};

class BusRecorder {
 public:
  BusRecorder(std::string interface, std::string directory, const BusRecorderConfig& config);
  ~BusRecorder();  // writes a recording under way (up to now), then joins
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  // From the loop.
  void trigger(RecordingTrigger why, double wall_s) noexcept;
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  RecordingTrigger last_trigger() const noexcept { return last_why_.load(std::memory_order_relaxed); }
  int last_error() const noexcept { return last_error_.load(std::memory_order_relaxed); }
  const std::string& directory() const noexcept { return directory_; }

 private:
  void run();
  void write_recording();
  void prune() const;

  std::string interface_, directory_;
  BusRecorderConfig config_;
  EventRecorder recorder_;
  std::atomic<double> trigger_s_{0};
  std::atomic<RecordingTrigger> pending_{RecordingTrigger::none};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<RecordingTrigger> last_why_{RecordingTrigger::none};
  std::atomic<int> last_error_{0};
  std::thread thread_;
};

}  // namespace brake::diagnostics
