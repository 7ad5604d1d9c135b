#include "brake/diagnostics/uds_service.hpp"

#include <sys/random.h>

#include <cerrno>
#include <chrono>
#include <system_error>

#include "brake/runtime/periodic_timer.hpp"
#include "brake/socketcan/isotp_socket.hpp"

namespace brake::diagnostics {
namespace {

namespace uds = proto::uds;
using namespace std::chrono_literals;

// Errors of one message (a reception timed out, frames out of sequence, the
// interface down for a while): the socket stays usable.
bool transient(int err) {
  return err == EAGAIN || err == EINTR || err == ECOMM || err == EILSEQ || err == EBADMSG || err == EMSGSIZE ||
         err == ETIMEDOUT || err == EPROTO || err == ENETDOWN;
}

std::array<std::uint8_t, uds::kSeedBytes> entropy() {
  std::array<std::uint8_t, uds::kSeedBytes> bytes{};
  std::size_t n = 0;
  while (n < bytes.size()) {  // blocks only before the kernel's pool is initialised, at early boot
    const ssize_t got = ::getrandom(bytes.data() + n, bytes.size() - n, 0);
    if (got > 0) n += static_cast<std::size_t>(got);
  }
  return bytes;
}

}  // namespace

UdsService::UdsService(const UdsServiceConfig& config, const UdsIdentity& identity, std::vector<std::uint8_t> secret)
    : config_(config), server_(identity, std::move(secret), config.session_timeout_s), thread_([this] { run(); }) {}

UdsService::~UdsService() {
  stop_.store(true);
  thread_.join();
}

std::optional<ClearRequest> UdsService::clear_pending() const noexcept {
  if (clear_ticket_.load(std::memory_order_acquire) == done_ticket_.load(std::memory_order_relaxed)) return std::nullopt;
  const long dtc = clear_dtc_.load(std::memory_order_relaxed);
  return ClearRequest{dtc < 0 ? std::nullopt : std::optional<std::size_t>(static_cast<std::size_t>(dtc))};
}

void UdsService::cleared() noexcept {
  done_ticket_.store(clear_ticket_.load(std::memory_order_acquire), std::memory_order_release);
}

bool UdsService::wait_cleared(std::uint32_t ticket) const {
  // The loop takes it within a period; two seconds without means the loop is
  // stalled, and the watchdog restarts the daemon.
  for (int i = 0; i < 400 && !stop_.load(); ++i) {
    if (done_ticket_.load(std::memory_order_acquire) == ticket) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

std::size_t UdsService::serve(std::span<const std::uint8_t> request) {
  live_.take();
  faults_.take();
  auto answer = server_.handle({request, runtime::monotonic_s(), entropy()}, live_.latest(), faults_.latest(), response_);
  // The server is this thread's; the loop reads its counters through these.
  unlocks_.store(server_.unlocks(), std::memory_order_relaxed);
  lockouts_.store(server_.lockouts(), std::memory_order_relaxed);
  if (answer.clear) {
    clear_dtc_.store(answer.clear->dtc ? static_cast<long>(*answer.clear->dtc) : -1, std::memory_order_relaxed);
    const auto ticket = clear_ticket_.fetch_add(1, std::memory_order_release) + 1;
    if (!wait_cleared(ticket))
      answer.length = UdsServer::negative(uds::sid::clear_dtc, uds::nrc::conditions_not_correct, response_);
  }
  return answer.length;
}

void UdsService::run() {
  std::array<std::uint8_t, socketcan::IsoTpSocket::kMaxMessage> request{};
  while (!stop_.load()) {
    std::optional<socketcan::IsoTpSocket> socket;
    try {
      socket.emplace(config_.interface, config_.request_id, config_.response_id, config_.tx_padding);
      last_error_.store(0, std::memory_order_relaxed);
      open_.store(true, std::memory_order_relaxed);
    } catch (const std::system_error& e) {
      last_error_.store(e.code().value(), std::memory_order_relaxed);
      open_.store(false, std::memory_order_relaxed);
      for (int i = 0; i < 10 && !stop_.load(); ++i) std::this_thread::sleep_for(100ms);
      continue;
    }
    while (!stop_.load()) {
      if (!socket->wait(200ms)) continue;
      const long n = socket->receive(request);
      if (n < 0) {
        if (transient(static_cast<int>(-n))) continue;
        last_error_.store(static_cast<int>(-n), std::memory_order_relaxed);
        open_.store(false, std::memory_order_relaxed);
        break;  // reopened above
      }
      if (const auto length = serve({request.data(), static_cast<std::size_t>(n)}))
        socket->send({response_.data(), length});  // a tester gone meanwhile is its own problem
    }
  }
}

}  // namespace brake::diagnostics
