#include "brake/plant/can_bus_timing.hpp"

#include <algorithm>

#include "brake/proto/busload.hpp"

namespace brake::plant {

void CanBusTiming::send(const proto::Frame& frame, To to, double at_s) noexcept {
  if (count_ == kCapacity) {
    ++dropped_;
    return;
  }
  waiting_[(head_ + count_++) % kCapacity] = {frame, to, at_s, sequence_++};
}

bool CanBusTiming::start_next(double until_s) noexcept {
  if (count_ == 0) return false;
  if (ideal()) {
    // As vcan: in the order sent, the moment each is sent.
    on_wire_ = waiting_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    idle_from_s_ = on_wire_.ready_s;
    busy_ = true;
    return true;
  }
  // The bus is free from idle_from_s_; arbitration begins then, or when the first frame is ready.
  double start = kNever;
  for (std::size_t i = 0; i < count_; ++i) start = std::min(start, at(i).ready_s);
  start = std::max(start, idle_from_s_);
  if (start > until_s) return false;
  // Among the frames ready at the start the lowest ID wins; of equal IDs, the one sent first.
  std::size_t winner = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    const auto& w = at(i);
    if (w.ready_s > start) continue;
    if (winner == count_ || w.frame.id < at(winner).frame.id ||
        (w.frame.id == at(winner).frame.id && w.sequence < at(winner).sequence))
      winner = i;
  }
  on_wire_ = at(winner);
  at(winner) = at(count_ - 1);  // the queue has no order of its own: arbitration picks from all of it
  --count_;
  idle_from_s_ = start + proto::frame_bits(on_wire_.frame) / bitrate_bps_;
  busy_ = true;
  return true;
}

}  // namespace brake::plant
