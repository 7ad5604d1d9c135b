#pragma once
// The service manager protocol through libsystemd's sd_notify: READY=1,
// STATUS=, WATCHDOG=1, STOPPING=1. Without NOTIFY_SOCKET (not under systemd)
// every call is a no-op.
#include <chrono>
#include <string_view>

namespace brake::runtime {

class Notifier {
 public:
  Notifier() noexcept;
  void ready(std::string_view status) noexcept;
  void status(std::string_view status) noexcept;
  void watchdog() noexcept;
  void stopping() noexcept;
  // WatchdogSec of the unit; zero when no watchdog is asked for.
  std::chrono::microseconds watchdog_interval() const noexcept { return watchdog_; }

 private:
  void send(std::string_view prefix, std::string_view text) noexcept;
  std::chrono::microseconds watchdog_{0};
};

}  // namespace brake::runtime
