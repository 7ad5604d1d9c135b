#include "brake/diagnostics/event_recorder.hpp"

#include <stdexcept>

namespace brake::diagnostics {

const char* trigger_name(RecordingTrigger why) noexcept {
  switch (why) {
    case RecordingTrigger::dtc_onset: return "dtc";
    case RecordingTrigger::emergency: return "emergency";
    case RecordingTrigger::decel_shortfall: return "shortfall";
    case RecordingTrigger::none: break;
  }
  return "none";
}

EventRecorder::EventRecorder(std::size_t capacity, double before_s, double after_s)
    : ring_(capacity), before_s_(before_s), after_s_(after_s) {
  if (capacity == 0) throw std::invalid_argument("event recorder: capacity 0");
}

void EventRecorder::add(const RecordedFrame& f) noexcept {
  ring_[head_] = f;
  head_ = (head_ + 1) % ring_.size();
  if (size_ < ring_.size()) ++size_;
}

bool EventRecorder::trigger(RecordingTrigger why, double time_s) noexcept {
  if (window_) return false;
  window_ = Window{why, time_s, time_s - before_s_, time_s + after_s_};
  return true;
}

}  // namespace brake::diagnostics
