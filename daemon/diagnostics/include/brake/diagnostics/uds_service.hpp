#pragma once
// The UDS server's shell: a thread of normal priority on a CAN_ISOTP socket
// that answers one request at a time from the newest values the loop
// published (triple buffers: the loop copies and exchanges, never waits). A
// ClearDiagnosticInformation is handed to the loop, which owns the fault
// memory, and answered once the loop has carried it out. When the socket
// cannot be opened or fails (no can-isotp, the interface gone), the thread
// retries every second and the loop runs on untouched.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "brake/diagnostics/uds_server.hpp"
#include "brake/runtime/triple_buffer.hpp"

namespace brake::diagnostics {

struct UdsServiceConfig {
  std::string interface;
  std::uint32_t request_id = 0x7E0, response_id = 0x7E8;
  double session_timeout_s = 5.0;
  std::optional<std::uint8_t> tx_padding = 0xCC;
};

class UdsService {
 public:
  UdsService(const UdsServiceConfig& config, const UdsIdentity& identity, std::vector<std::uint8_t> secret);
  ~UdsService();  // joins within about a second
  UdsService(const UdsService&) = delete;
  UdsService& operator=(const UdsService&) = delete;

  // From the loop.
  void publish(const LiveValues& live) noexcept { live_.publish(live); }
  void publish(const FaultImage& faults) noexcept { faults_.publish(faults); }
  // A clear a tester asked for and the loop has not carried out yet; the loop
  // clears, publishes the fault image, then calls cleared().
  std::optional<ClearRequest> clear_pending() const noexcept;
  void cleared() noexcept;

  // For the loop's log: 0 while the socket is open, else the errno of the failure.
  int last_error() const noexcept { return last_error_.load(std::memory_order_relaxed); }
  bool open() const noexcept { return open_.load(std::memory_order_relaxed); }
  std::uint64_t unlocks() const noexcept { return unlocks_.load(std::memory_order_relaxed); }
  std::uint64_t lockouts() const noexcept { return lockouts_.load(std::memory_order_relaxed); }
  const UdsServiceConfig& config() const noexcept { return config_; }

 private:
  void run();
  // The response to one request, in response_; its length (0: none).
  std::size_t serve(std::span<const std::uint8_t> request);
  bool wait_cleared(std::uint32_t ticket) const;

  UdsServiceConfig config_;
  UdsServer server_;
  std::array<std::uint8_t, UdsServer::kMaxResponse> response_{};
  runtime::TripleBuffer<LiveValues> live_;
  runtime::TripleBuffer<FaultImage> faults_;
  // The clear handshake: the thread raises clear_ticket_, the loop answers with done_ticket_.
  std::atomic<std::uint32_t> clear_ticket_{0}, done_ticket_{0};
  std::atomic<long> clear_dtc_{-1};  // -1: every DTC
  std::atomic<bool> stop_{false}, open_{false};
  std::atomic<int> last_error_{0};
  std::atomic<std::uint64_t> unlocks_{0}, lockouts_{0};
  std::thread thread_;
};

}  // namespace brake::diagnostics
