#pragma once
// The gateway's view of the train: the newest accepted value of every input
// frame with its arrival time. A frame is accepted only when its length, CRC,
// ranges and alive counter are right and its sender belongs to the configured
// train; a value older than its timeout is stale. Pure: time is an argument.
#include <array>
#include <cstdint>
#include <limits>

#include "brake/control/controller.hpp"
#include "brake/proto/codec.hpp"
#include "brake/proto/e2e.hpp"

namespace brake::gateway {

struct Timeouts {
  double command_s = 0.100;   // TCMS sends every period; 10 periods lost -> full-service braking
  double feedback_s = 0.025;  // bogie feedback: 2.5 periods, so a lost bogie unit shows within 3
  double ed_s = 0.025;
};

enum class Rejection : std::uint8_t { length, crc, out_of_range, counter, unexpected_sender, count };
const char* to_string(Rejection r) noexcept;

struct RejectionCounts {
  std::array<std::uint64_t, static_cast<std::size_t>(Rejection::count)> by_reason{};
  std::uint64_t total() const noexcept;
  std::uint64_t operator[](Rejection r) const noexcept { return by_reason[static_cast<std::size_t>(r)]; }
};

class InputImage {
 public:
  InputImage(const control::TrainConfig& train, const Timeouts& timeouts) noexcept;

  // Returns true when the frame was accepted. Frames that are not inputs of
  // the gateway (other families) are ignored and return false without counting.
  bool receive(const proto::Frame& frame, double now_s) noexcept;
  // The controller's inputs at `now_s`, with validity from the ages.
  const control::Inputs& snapshot(double now_s) noexcept;
  // What the last snapshot() returned.
  const control::Inputs& last_snapshot() const noexcept { return inputs_; }
  const RejectionCounts& rejections() const noexcept { return rejections_; }
  // Counts a frame that failed its checks, by reason; also the other
  // gateway's, which the gateway unpacks itself. False when `error` is none.
  bool count_failed(proto::FrameError error) noexcept;
  // When the last frame of the train was accepted: whether this unit hears its bus.
  double last_accepted_s() const noexcept { return last_accepted_s_; }

 private:
  struct Sender {
    proto::CounterChecker counter;
    double timeout_s = 0;
    double last_s = -std::numeric_limits<double>::infinity();
    bool fresh(double now_s) const noexcept { return now_s - last_s <= timeout_s; }
  };
  bool reject(Rejection r) noexcept;
  void store(const proto::Decoded& d) noexcept;

  const control::TrainConfig* train_;
  Sender command_;
  std::array<Sender, control::kMaxBogies> bogies_{};
  std::array<Sender, control::kMaxCars> ed_{};
  control::Inputs inputs_{};
  RejectionCounts rejections_{};
  double last_accepted_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace brake::gateway
