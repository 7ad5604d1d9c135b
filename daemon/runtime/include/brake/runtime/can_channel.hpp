#pragma once
// A CAN_RAW socket in the Asio loop that survives its interface: frames are
// drained as they arrive; when the interface goes down (or disappears), the
// socket is closed and reopened once the interface is up again, without the
// process restarting. Sends never block: a full queue drops the frame.
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "brake/socketcan/can_socket.hpp"

namespace brake::runtime {

class CanChannel {
 public:
  using FrameHandler = std::function<void(const socketcan::Received&, socketcan::ReceiveResult)>;

  // Opens the socket; throws std::system_error naming the interface when it cannot.
  CanChannel(boost::asio::io_context& io, std::string interface, std::vector<socketcan::Filter> filters,
             std::uint32_t error_mask);
  ~CanChannel();

  // `on_frame` gets every frame and error frame (result frame or error_frame).
  void start(FrameHandler on_frame);
  // Reads everything queued now (also what the async read has not reached yet).
  void drain() noexcept;
  socketcan::SendResult send(const proto::Frame& frame) noexcept;

  bool up() const noexcept { return socket_.has_value(); }
  // While down: tries to reopen, at most once per kReopenIntervalS of
  // `now_s` (a missing interface is polled, not spun on); true when the
  // channel is up again. A try allocates nothing while the interface exists;
  // a missing one costs the exception that says so.
  bool try_reopen(double now_s) noexcept;
  static constexpr double kReopenIntervalS = 0.1;
  // Closes the socket after the interface was reported down.
  void mark_down() noexcept;
  const std::string& interface() const noexcept { return interface_; }
  int last_errno() const noexcept { return last_errno_; }

 private:
  // The memory of the one wait that is ever outstanding on the socket. Asio
  // otherwise takes it from a per-thread cache of one block that the loop's
  // timer shares: after a reopening there is one more operation in flight
  // than blocks, and every reopening cost a heap allocation in the loop.
  // Shared with the wait's handler: a wait cancelled when the channel closes
  // is freed by the io_context, which may outlive the channel.
  class WaitMemory {
   public:
    void* allocate(std::size_t size);
    void deallocate(void* p) noexcept;

   private:
    alignas(std::max_align_t) unsigned char storage_[256];
    bool used_ = false;
  };
  template <class T>
  struct WaitAllocator {
    using value_type = T;
    WaitMemory* memory;
    template <class U>
    WaitAllocator(const WaitAllocator<U>& other) noexcept : memory(other.memory) {}
    explicit WaitAllocator(WaitMemory* m) noexcept : memory(m) {}
    T* allocate(std::size_t n) { return static_cast<T*>(memory->allocate(n * sizeof(T))); }
    void deallocate(T* p, std::size_t) noexcept { memory->deallocate(p); }
    template <class U>
    bool operator==(const WaitAllocator<U>& other) const noexcept { return memory == other.memory; }
  };
  struct WaitHandler;

  void open();
  void wait();

  boost::asio::io_context& io_;
  std::string interface_;
  std::vector<socketcan::Filter> filters_;
  std::uint32_t error_mask_;
  std::optional<socketcan::CanSocket> socket_;
  std::optional<boost::asio::posix::stream_descriptor> descriptor_;
  FrameHandler on_frame_;
  int last_errno_ = 0;
  double last_reopen_try_s_ = -1e300;
  std::shared_ptr<WaitMemory> wait_memory_ = std::make_shared<WaitMemory>();
};

}  // namespace brake::runtime
