#pragma once
// One writer hands the newest value of T to one reader without a lock, an
// allocation or a system call: the writer copies into its own buffer and
// exchanges it with the middle one; the reader exchanges the middle one with
// its own when it holds something new. Neither ever waits for the other, and
// the reader always gets the newest complete value.
#include <array>
#include <atomic>

namespace brake::runtime {

template <class T>
class TripleBuffer {
 public:
  // The writer's side.
  void publish(const T& value) noexcept {
    buffers_[back_] = value;
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
  }
  // The reader's side: takes the newest value when one was published since
  // the last take (true), and latest() is it.
  bool take() noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
    return true;
  }
  const T& latest() const noexcept { return buffers_[front_]; }

 private:
  static constexpr unsigned kFresh = 4;
  std::array<T, 3> buffers_{};
  unsigned back_ = 0, front_ = 1;
  std::atomic<unsigned> middle_{2};  // index, | kFresh when it holds a value not yet taken
};

}  // namespace brake::runtime
