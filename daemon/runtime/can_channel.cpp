#include "brake/runtime/can_channel.hpp"

#include <cerrno>
#include <new>
#include <system_error>

namespace brake::runtime {

using socketcan::ReceiveResult;
using socketcan::SendResult;

CanChannel::CanChannel(boost::asio::io_context& io, std::string interface, std::vector<socketcan::Filter> filters,
                       std::uint32_t error_mask)
    : io_(io), interface_(std::move(interface)), filters_(std::move(filters)), error_mask_(error_mask) {
  open();
}

CanChannel::~CanChannel() { mark_down(); }

void CanChannel::open() {
  socket_.emplace(interface_, filters_, error_mask_);
  descriptor_.emplace(io_, socket_->native_handle());
}

void CanChannel::start(FrameHandler on_frame) {
  on_frame_ = std::move(on_frame);
  wait();
}

void* CanChannel::WaitMemory::allocate(std::size_t size) {
  if (!used_ && size <= sizeof storage_) {
    used_ = true;
    return storage_;
  }
  return ::operator new(size);  // a second wait: not this class's use
}

void CanChannel::WaitMemory::deallocate(void* p) noexcept {
  if (p == storage_) used_ = false;
  else ::operator delete(p);
}

struct CanChannel::WaitHandler {
  CanChannel* channel;
  std::shared_ptr<WaitMemory> memory;  // copied, not allocated
  using allocator_type = WaitAllocator<WaitHandler>;
  allocator_type get_allocator() const noexcept { return allocator_type(memory.get()); }
  void operator()(const boost::system::error_code& error) const {
    if (error) return;  // cancelled: closed or shutting down; the channel may be gone
    channel->drain();
    channel->wait();
  }
};

void CanChannel::wait() {
  if (!descriptor_) return;
  descriptor_->async_wait(boost::asio::posix::stream_descriptor::wait_read, WaitHandler{this, wait_memory_});
}

void CanChannel::drain() noexcept {
  if (!socket_) return;
  socketcan::Received received;
  for (;;) {
    const auto result = socket_->receive(received);
    if (result == ReceiveResult::frame || result == ReceiveResult::error_frame) {
      on_frame_(received, result);
      continue;
    }
    if (result == ReceiveResult::none) return;
    last_errno_ = result == ReceiveResult::network_down ? ENETDOWN : socket_->last_errno();
    on_frame_(received, result);  // the owner decides: network_down closes via mark_down()
    return;
  }
}

SendResult CanChannel::send(const proto::Frame& frame) noexcept {
  if (!socket_) return SendResult::network_down;
  const auto result = socket_->send(frame);
  if (result == SendResult::error) last_errno_ = socket_->last_errno();
  return result;
}

void CanChannel::mark_down() noexcept {
  if (descriptor_) {
    boost::system::error_code ignored;
    descriptor_->cancel(ignored);
    descriptor_->release();  // the CanSocket owns and closes the descriptor
    descriptor_.reset();
  }
  socket_.reset();
}

bool CanChannel::try_reopen(double now_s) noexcept {
  if (socket_) return true;
  if (now_s - last_reopen_try_s_ < kReopenIntervalS) return false;
  last_reopen_try_s_ = now_s;
  try {
    open();
  } catch (const std::system_error& e) {
    last_errno_ = e.code().value();
    return false;
  } catch (const std::bad_alloc&) {
    return false;
  }
  if (!socket_->interface_up()) {
    mark_down();
    return false;
  }
  wait();
  return true;
}

}  // namespace brake::runtime
