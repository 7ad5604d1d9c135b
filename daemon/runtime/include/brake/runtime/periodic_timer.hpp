#pragma once
// A fixed-period timer on absolute deadlines: a timerfd (CLOCK_MONOTONIC)
// armed once with its interval, waited on through Boost.Asio. Deadlines never
// drift with the handler's run time; when a handler runs late, the timerfd's
// expiration count says how many periods were missed (overruns). The daemon's
// loop and the latency benchmark use this very class.
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <functional>

namespace brake::runtime {

struct Tick {
  std::uint64_t expirations = 1;       // >1: periods were missed
  std::int64_t deadline_ns = 0;        // CLOCK_MONOTONIC deadline of the newest expired period
  std::int64_t woke_ns = 0;            // CLOCK_MONOTONIC when the handler started
  std::int64_t latency_ns() const { return woke_ns - deadline_ns; }
  double woke_s() const { return static_cast<double>(woke_ns) * 1e-9; }
};

std::int64_t monotonic_ns() noexcept;
timespec to_timespec(std::int64_t ns) noexcept;
inline double monotonic_s() noexcept { return static_cast<double>(monotonic_ns()) * 1e-9; }
// CLOCK_REALTIME: wall time for records a person reads later.
double wall_s() noexcept;

class PeriodicTimer {
 public:
  using Handler = std::function<void(const Tick&)>;

  // Throws std::system_error when no timerfd can be created.
  PeriodicTimer(boost::asio::io_context& io, std::chrono::nanoseconds period);
  ~PeriodicTimer();
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;

  // First deadline one period from now; `handler` runs on every expiry until stop().
  void start(Handler handler);
  void stop() noexcept;
  std::chrono::nanoseconds period() const noexcept { return period_; }

 private:
  void wait();

  boost::asio::posix::stream_descriptor fd_;
  std::chrono::nanoseconds period_;
  std::int64_t next_deadline_ns_ = 0;
  Handler handler_;
  bool running_ = false;
};

}  // namespace brake::runtime
