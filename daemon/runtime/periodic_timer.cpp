#include "brake/runtime/periodic_timer.hpp"

#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace brake::runtime {
namespace {

int make_timerfd() {
  const int fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "timerfd_create");
  return fd;
}

}  // namespace

timespec to_timespec(std::int64_t ns) noexcept {
  return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

std::int64_t monotonic_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

double wall_s() noexcept {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

PeriodicTimer::PeriodicTimer(boost::asio::io_context& io, std::chrono::nanoseconds period)
    : fd_(io, make_timerfd()), period_(period) {}

PeriodicTimer::~PeriodicTimer() { stop(); }

void PeriodicTimer::start(Handler handler) {
  handler_ = std::move(handler);
  next_deadline_ns_ = monotonic_ns() + period_.count();
  itimerspec spec{};
  spec.it_value = to_timespec(next_deadline_ns_);
  spec.it_interval = to_timespec(period_.count());
  if (timerfd_settime(fd_.native_handle(), TFD_TIMER_ABSTIME, &spec, nullptr) < 0)
    throw std::system_error(errno, std::generic_category(), "timerfd_settime");
  running_ = true;
  wait();
}

void PeriodicTimer::stop() noexcept {
  running_ = false;
  boost::system::error_code ignored;
  fd_.cancel(ignored);
  const itimerspec off{};
  timerfd_settime(fd_.native_handle(), 0, &off, nullptr);
}

void PeriodicTimer::wait() {
  fd_.async_wait(boost::asio::posix::stream_descriptor::wait_read, [this](const boost::system::error_code& error) {
    if (error || !running_) return;
    Tick tick;
    tick.woke_ns = monotonic_ns();
    std::uint64_t expirations = 0;
    if (::read(fd_.native_handle(), &expirations, sizeof expirations) == sizeof expirations && expirations > 0) {
      tick.expirations = expirations;
      next_deadline_ns_ += static_cast<std::int64_t>(expirations) * period_.count();
      tick.deadline_ns = next_deadline_ns_ - period_.count();
      handler_(tick);
    }
    if (running_) wait();
  });
}

}  // namespace brake::runtime
