#pragma once
// A CAN_ISOTP socket (ISO 15765-2, the kernel's can-isotp module): whole
// messages up to 4095 bytes in and out on one pair of 11-bit CAN IDs, the
// kernel doing segmentation, flow control and its timeouts. The UDS server of
// brake-gatewayd and the tester of brakectl both use it.
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace brake::socketcan {

class IsoTpSocket {
 public:
  static constexpr std::size_t kMaxMessage = 4095;

  // Receives on rx_id, sends on tx_id; with `tx_padding`, every frame it
  // sends is 8 bytes long, filled with that byte (ISO 15765-2 recommends
  // 0xCC; many testers and bogie-side stacks expect padded frames). Throws
  // std::system_error naming the interface, and the module when the kernel
  // has no CAN_ISOTP.
  IsoTpSocket(std::string_view interface, std::uint32_t rx_id, std::uint32_t tx_id,
              std::optional<std::uint8_t> tx_padding = std::nullopt);
  ~IsoTpSocket();
  IsoTpSocket(const IsoTpSocket&) = delete;
  IsoTpSocket& operator=(const IsoTpSocket&) = delete;

  // Waits up to `timeout` for a message: true when one is there.
  bool wait(std::chrono::milliseconds timeout) const noexcept;
  // One whole message into `out`: its length; -errno on failure (a message
  // longer than `out` is -EMSGSIZE).
  long receive(std::span<std::uint8_t> out) noexcept;
  // One whole message; blocks until the kernel has sent it or given up
  // (the receiver's flow control timed out: -ECOMM). 0 or -errno.
  int send(std::span<const std::uint8_t> message) noexcept;
  const std::string& interface() const noexcept { return interface_; }

 private:
  int fd_ = -1;
  std::string interface_;
};

}  // namespace brake::socketcan
