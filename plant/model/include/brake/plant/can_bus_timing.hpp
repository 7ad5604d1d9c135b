#pragma once
// The bus between the train's nodes and the gateway, as the lockstep sees it.
// At 0 bit/s it is ideal, as vcan is: a frame arrives the moment it is sent.
// At a bitrate, each frame takes its stuffed length on the wire (proto's
// frame_bits), one at a time, and when the bus falls idle the lowest ID of
// the frames waiting wins arbitration. Pure: time is an argument, no heap.
#include <array>
#include <cstdint>

#include "brake/proto/frame.hpp"

namespace brake::plant {

class CanBusTiming {
 public:
  enum class To : std::uint8_t { gateway, train };
  static constexpr std::size_t kCapacity = 128;  // frames waiting; more than three periods' worth

  explicit CanBusTiming(double bitrate_bps = 0) noexcept : bitrate_bps_(bitrate_bps) {}

  // A frame handed to the controller at `at_s`. A full queue drops it and counts it.
  void send(const proto::Frame& frame, To to, double at_s) noexcept;
  // Every frame whose last bit is on the wire by `until_s`, in bus order:
  // deliver(frame, to, arrival_s).
  template <class Deliver>
  void deliver(double until_s, Deliver&& deliver);

  std::uint64_t dropped() const noexcept { return dropped_; }
  bool ideal() const noexcept { return bitrate_bps_ <= 0; }

 private:
  struct Waiting {
    proto::Frame frame;
    To to;
    double ready_s;
    std::uint64_t sequence;  // the order sent, for ties
  };
  static constexpr double kNever = 1e300;
  // Starts the next frame if the bus is idle by `until_s`; false when nothing can start by then.
  bool start_next(double until_s) noexcept;
  Waiting& at(std::size_t i) noexcept { return waiting_[(head_ + i) % kCapacity]; }

  double bitrate_bps_;
  std::array<Waiting, kCapacity> waiting_{};  // a ring: in order for the ideal bus, any order at a bitrate
  std::size_t head_ = 0, count_ = 0;
  std::uint64_t sequence_ = 0;
  bool busy_ = false;
  Waiting on_wire_{};
  double idle_from_s_ = 0;   // when the frame on the wire ends, or ended
  std::uint64_t dropped_ = 0;
};

template <class Deliver>
void CanBusTiming::deliver(double until_s, Deliver&& deliver) {
  for (;;) {
    if (!busy_ && !start_next(until_s)) return;
    if (idle_from_s_ > until_s) return;
    busy_ = false;
    deliver(on_wire_.frame, on_wire_.to, idle_from_s_);
  }
}

}  // namespace brake::plant
