#include "brake/plant/can_bus_timing.hpp"

#include <algorithm>

#include "brake/proto/busload.hpp"

namespace brake::plant {

void CanBusTiming::send(const proto::Frame& frame, To to, double at_s) noexcept {
  if (count_ == kCapacity) {
    ++dropped_;
    return;
  }
  waiting_[count_++] = {frame, to, at_s};
}

bool CanBusTiming::start_next(double until_s) noexcept {
  if (count_ == 0) return false;
  // The bus is free from idle_from_s_; arbitration begins then, or when the first frame is ready.
  double start = waiting_[0].ready_s;
  for (std::size_t i = 1; i < count_; ++i) start = std::min(start, waiting_[i].ready_s);
  start = std::max(start, idle_from_s_);
  if (start > until_s) return false;
  // Among the frames ready at the start, the lowest ID wins; on a tie, the one sent first.
  std::size_t winner = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    if (waiting_[i].ready_s > start) continue;
    if (winner == count_ || waiting_[i].frame.id < waiting_[winner].frame.id) winner = i;
  }
  on_wire_ = waiting_[winner];
  std::move(waiting_.begin() + static_cast<std::ptrdiff_t>(winner) + 1,
            waiting_.begin() + static_cast<std::ptrdiff_t>(count_), waiting_.begin() + static_cast<std::ptrdiff_t>(winner));
  --count_;
  idle_from_s_ = ideal() ? std::max(start, on_wire_.ready_s) : start + proto::frame_bits(on_wire_.frame) / bitrate_bps_;
  busy_ = true;
  return true;
}

}  // namespace brake::plant
