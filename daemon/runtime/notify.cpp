#include "brake/runtime/notify.hpp"

#include <systemd/sd-daemon.h>

#include <array>
#include <cstdint>

namespace brake::runtime {

Notifier::Notifier() noexcept {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_ = std::chrono::microseconds(usec);
}

void Notifier::send(std::string_view prefix, std::string_view text) noexcept {
  // A fixed buffer: the loop calls this and must not allocate.
  std::array<char, 512> message{};
  const auto n = prefix.copy(message.data(), message.size() - 1);
  text.copy(message.data() + n, message.size() - 1 - n);
  sd_notify(0, message.data());
}

void Notifier::ready(std::string_view status) noexcept { send("READY=1\nSTATUS=", status); }
void Notifier::status(std::string_view status) noexcept { send("STATUS=", status); }
void Notifier::watchdog() noexcept { send("WATCHDOG=1", ""); }
void Notifier::stopping() noexcept { send("STOPPING=1", ""); }

}  // namespace brake::runtime
