#pragma once
// A CAN_RAW socket on one interface. Opening errors throw (start-up, they name
// the interface); send and receive are non-blocking and report what happened
// as values, so the real-time loop never sees an exception.
#include <cstdint>
#include <ctime>
#include <span>
#include <string>
#include <string_view>

#include "brake/proto/frame.hpp"

namespace brake::socketcan {

struct Filter {
  std::uint32_t id;
  std::uint32_t mask;
  bool extended = false;
  static Filter standard(std::uint32_t id, std::uint32_t mask) { return {id, mask, false}; }
  static Filter extended_id(std::uint32_t id, std::uint32_t mask) { return {id, mask, true}; }
};

// CAN error frame classes (linux/can/error.h CAN_ERR_*), as our own names.
enum ErrorClass : std::uint32_t {
  error_tx_timeout = 0x001,
  error_lost_arbitration = 0x002,
  error_controller = 0x004,
  error_protocol = 0x008,
  error_transceiver = 0x010,
  error_no_ack = 0x020,
  error_bus_off = 0x040,
  error_bus_error = 0x080,
  error_restarted = 0x100,
  error_all = 0x1FFFFFFF,
};

enum class SendResult : std::uint8_t {
  sent,
  queue_full,    // ENOBUFS/EAGAIN: the frame is dropped, never queued behind newer ones
  network_down,  // ENETDOWN/ENXIO/ENODEV: interface down or gone
  error,
};

enum class ReceiveResult : std::uint8_t { frame, error_frame, none, network_down, error };

struct Received {
  proto::Frame frame;
  std::uint32_t error_class = 0;  // ErrorClass bits, for error frames
  timespec timestamp{};           // kernel receive time (SO_TIMESTAMPNS), CLOCK_REALTIME
};

class CanSocket {
 public:
  // At most this many filters: their kernel form is built on the stack, so a
  // reopen after interface loss allocates nothing while the interface exists.
  static constexpr std::size_t kMaxFilters = 16;

  // Throws std::system_error naming the interface when it does not exist,
  // AF_CAN is missing or there are more than kMaxFilters filters.
  // error_mask selects which error frames are delivered.
  CanSocket(std::string_view interface, std::span<const Filter> filters, std::uint32_t error_mask = 0);
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  int native_handle() const noexcept { return fd_; }
  const std::string& interface() const noexcept { return interface_; }

  SendResult send(const proto::Frame& frame) noexcept;
  ReceiveResult receive(Received& out) noexcept;
  // The interface exists and is administratively up (SIOCGIFFLAGS on this socket).
  bool interface_up() const noexcept;
  // Errno of the last `error` result, for the log.
  int last_errno() const noexcept { return last_errno_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
  std::string interface_;
};

}  // namespace brake::socketcan
