#pragma once
// spdlog set up for where the process runs: under systemd (stderr connected
// to the journal, JOURNAL_STREAM) messages go to the journal with their
// priority and no timestamp of our own; otherwise to stderr with timestamps.
#include <memory>
#include <string>

#include <spdlog/logger.h>

namespace brake::runtime {

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, bool verbose);

// At most one message per `interval_s` for one kind of fault; the rest are
// counted and the count is reported with the next message let through.
class LogLimit {
 public:
  explicit LogLimit(double interval_s = 5.0) noexcept : interval_s_(interval_s) {}
  // True when a message may be logged now; `suppressed` then holds how many were held back.
  bool allow(double now_s, unsigned long& suppressed) noexcept;

 private:
  double interval_s_;
  double last_s_ = -1e300;
  unsigned long held_ = 0;
};

}  // namespace brake::runtime
