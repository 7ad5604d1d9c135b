#pragma once
// The event recorder's core: a ring of the last frames on the bus (received
// and sent, with their kernel timestamps) and the window of one recording:
// from `before_s` ahead of its trigger to `after_s` past it. A trigger while a
// recording is under way is part of that recording. Pure: frames and time are
// arguments; the ring is allocated once, at construction.
#include <cstdint>
#include <optional>
#include <vector>

#include "brake/proto/frame.hpp"

namespace brake::diagnostics {

struct RecordedFrame {
  double time_s = 0;  // CLOCK_REALTIME, as candump -L shows it
  proto::Frame frame;
  bool error_frame = false;  // frame.id holds the error class
};

enum class RecordingTrigger : std::uint8_t { none, dtc_onset, emergency, decel_shortfall };
const char* trigger_name(RecordingTrigger why) noexcept;

class EventRecorder {
 public:
  EventRecorder(std::size_t capacity, double before_s, double after_s);

  void add(const RecordedFrame& f) noexcept;
  // False when a recording is under way already (this trigger is inside it).
  bool trigger(RecordingTrigger why, double time_s) noexcept;
  // The recording under way has its whole window.
  bool complete(double now_s) const noexcept { return window_ && now_s > window_->to_s; }

  struct Window {
    RecordingTrigger why = RecordingTrigger::none;
    double trigger_s = 0, from_s = 0, to_s = 0;
  };
  const std::optional<Window>& window() const noexcept { return window_; }
  // The window's frames, oldest first, to `each`; then the recording is closed.
  template <typename Each>
  void take(Each&& each) {
    for (std::size_t k = 0; k < size_; ++k) {
      const auto& f = ring_[(head_ + ring_.size() - size_ + k) % ring_.size()];
      if (f.time_s >= window_->from_s && f.time_s <= window_->to_s) each(f);
    }
    window_.reset();
  }
  std::size_t size() const noexcept { return size_; }

 private:
  std::vector<RecordedFrame> ring_;
  std::size_t head_ = 0, size_ = 0;
  double before_s_, after_s_;
  std::optional<Window> window_;
};

}  // namespace brake::diagnostics
