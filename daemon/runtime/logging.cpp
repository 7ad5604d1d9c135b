#include "brake/runtime/logging.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>

namespace brake::runtime {
namespace {

// systemd sets JOURNAL_STREAM=DEV:INODE of the stream it connected; it counts
// only if that is still our stderr (not a redirect by a wrapper).
bool stderr_is_journal() {
  const char* stream = std::getenv("JOURNAL_STREAM");
  if (!stream) return false;
  unsigned long long dev = 0, ino = 0;
  if (std::sscanf(stream, "%llu:%llu", &dev, &ino) != 2) return false;
  struct stat st {};
  return fstat(2, &st) == 0 && st.st_dev == dev && st.st_ino == ino;
}

}  // namespace

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, bool verbose) {
  std::shared_ptr<spdlog::logger> logger;
  if (stderr_is_journal()) {
    logger = std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::systemd_sink_st>(name));
    logger->set_pattern("%v");
  } else {
    logger = std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::stderr_color_sink_st>());
    logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %^%l%$: %v");
  }
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  logger->flush_on(spdlog::level::info);
  return logger;
}

bool LogLimit::allow(double now_s, unsigned long& suppressed) noexcept {
  if (now_s - last_s_ < interval_s_) {
    ++held_;
    return false;
  }
  suppressed = held_;
  held_ = 0;
  last_s_ = now_s;
  return true;
}

}  // namespace brake::runtime
