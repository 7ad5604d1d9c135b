#include "brake/socketcan/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "socket_error.hpp"

namespace brake::socketcan {
namespace {

bool is_down(int err) { return err == ENETDOWN || err == ENXIO || err == ENODEV; }

}  // namespace

CanSocket::CanSocket(std::string_view interface, std::span<const Filter> filters, std::uint32_t error_mask)
    : interface_(interface) {
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) fail(interface_, "invalid interface name", EINVAL);
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(interface_, "cannot open a CAN_RAW socket (is the can-raw module loaded?)", errno);
  try {
    const unsigned index = if_nametoindex(interface_.c_str());
    if (index == 0) fail(interface_, "no such interface", errno ? errno : ENODEV);

    if (filters.size() > kMaxFilters) fail(interface_, "more than " + std::to_string(kMaxFilters) + " CAN filters", EINVAL);
    std::array<can_filter, kMaxFilters> kernel_filters{};
    for (std::size_t i = 0; i < filters.size(); ++i) {
      const auto& f = filters[i];
      auto& k = kernel_filters[i];
      k.can_id = f.extended ? (f.id | CAN_EFF_FLAG) : f.id;
      // Match the frame format too, so a standard filter never passes an extended ID.
      k.can_mask = (f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    // No filter given: receive everything (the kernel default). An empty list drops all.
    if (!filters.empty() &&
        setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0)
      fail(interface_, "CAN_RAW_FILTER", errno);
    const can_err_mask_t err_mask = error_mask & CAN_ERR_MASK;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
      fail(interface_, "CAN_RAW_ERR_FILTER", errno);
    const int on = 1;
    if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) fail(interface_, "SO_TIMESTAMPNS", errno);

    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) fail(interface_, "bind", errno);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) ::close(fd_);
}

SendResult CanSocket::send(const proto::Frame& frame) noexcept {
  can_frame k{};
  k.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  k.len = frame.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : frame.len;
  std::memcpy(k.data, frame.data.data(), k.len);
  const ssize_t n = ::send(fd_, &k, sizeof k, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof k)) return SendResult::sent;
  last_errno_ = n < 0 ? errno : EIO;
  if (last_errno_ == ENOBUFS || last_errno_ == EAGAIN) return SendResult::queue_full;
  if (is_down(last_errno_)) return SendResult::network_down;
  return SendResult::error;
}

ReceiveResult CanSocket::receive(Received& out) noexcept {
  can_frame k{};
  iovec iov{&k, sizeof k};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    last_errno_ = errno;
    if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == EINTR) return ReceiveResult::none;
    return is_down(last_errno_) ? ReceiveResult::network_down : ReceiveResult::error;
  }
  if (n != static_cast<ssize_t>(sizeof k)) {
    last_errno_ = EMSGSIZE;
    return ReceiveResult::error;
  }
  out.timestamp = {};
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS)
      std::memcpy(&out.timestamp, CMSG_DATA(c), sizeof out.timestamp);
  out.frame = {};
  out.frame.extended = (k.can_id & CAN_EFF_FLAG) != 0;
  out.frame.id = k.can_id & (out.frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.frame.len = k.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : k.len;
  std::memcpy(out.frame.data.data(), k.data, out.frame.len);
  if (k.can_id & CAN_ERR_FLAG) {
    out.error_class = k.can_id & CAN_ERR_MASK;
    return ReceiveResult::error_frame;
  }
  out.error_class = 0;
  return ReceiveResult::frame;
}

bool CanSocket::interface_up() const noexcept {
  ifreq request{};
  interface_.copy(request.ifr_name, IFNAMSIZ - 1);
  return ioctl(fd_, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_UP);
}

}  // namespace brake::socketcan
