#include "brake/socketcan/isotp_socket.hpp"

#include <linux/can.h>
#include <linux/can/isotp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>

#include "socket_error.hpp"

namespace brake::socketcan {

IsoTpSocket::IsoTpSocket(std::string_view interface, std::uint32_t rx_id, std::uint32_t tx_id,
                         std::optional<std::uint8_t> tx_padding)
    : interface_(interface) {
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) fail(interface_, "invalid interface name", EINVAL);
  if (rx_id > CAN_SFF_MASK || tx_id > CAN_SFF_MASK) fail(interface_, "ISO-TP IDs must be 11-bit", EINVAL);
  fd_ = ::socket(PF_CAN, SOCK_DGRAM | SOCK_CLOEXEC, CAN_ISOTP);
  if (fd_ < 0) fail(interface_, "cannot open a CAN_ISOTP socket (is the can-isotp module available?)", errno);
  if (tx_padding) {
    can_isotp_options options{};  // frame_txtime 0: the kernel's default
    options.flags = CAN_ISOTP_TX_PADDING;
    options.txpad_content = *tx_padding;
    if (setsockopt(fd_, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &options, sizeof options) < 0) {
      const int err = errno;
      ::close(fd_);
      fail(interface_, "CAN_ISOTP_OPTS", err);
    }
  }
  const unsigned index = if_nametoindex(interface_.c_str());
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  addr.can_addr.tp.rx_id = rx_id;
  addr.can_addr.tp.tx_id = tx_id;
  const int err = index == 0 ? ENODEV : bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0 ? errno : 0;
  if (err) {
    ::close(fd_);
    fail(interface_, index == 0 ? "no such interface" : "bind (ISO-TP)", err);
  }
}

IsoTpSocket::~IsoTpSocket() { ::close(fd_); }

bool IsoTpSocket::wait(std::chrono::milliseconds timeout) const noexcept {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0 && (p.revents & (POLLIN | POLLERR));
}

long IsoTpSocket::receive(std::span<std::uint8_t> out) noexcept {
  // One byte more than `out` holds tells a message that did not fit.
  std::array<std::uint8_t, kMaxMessage + 1> buffer;
  const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT);
  if (n < 0) return -errno;
  if (static_cast<std::size_t>(n) > out.size()) return -EMSGSIZE;
  std::copy_n(buffer.begin(), n, out.begin());
  return n;
}

int IsoTpSocket::send(std::span<const std::uint8_t> message) noexcept {
  const ssize_t n = ::send(fd_, message.data(), message.size(), 0);
  if (n < 0) return -errno;
  return n == static_cast<ssize_t>(message.size()) ? 0 : -EIO;
}

}  // namespace brake::socketcan
