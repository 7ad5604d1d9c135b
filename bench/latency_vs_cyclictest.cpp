// Wakeup latency of the daemon's periodic loop (runtime::PeriodicTimer, the
// very class brake-gatewayd runs on) against cyclictest at the same period
// and priority, alternating in one run, the same number of cycles each; and
// as a control, cyclictest's own loop run in this process.
// Latency: time the handler starts minus the absolute deadline.
//   latency_vs_cyclictest [--period-us 10000] [--cycles 1000] [--rounds 3] [--priority 80]
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <ctime>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "brake/runtime/periodic_timer.hpp"
#include "brake/runtime/realtime.hpp"

namespace rt = brake::runtime;

namespace {

constexpr std::size_t kHistogramMaxUs = 20000;

// Latencies in whole microseconds, as cyclictest's histogram counts them.
using Histogram = std::vector<std::uint64_t>;

void ours(long period_us, long cycles, Histogram& histogram) {
  boost::asio::io_context io(1);
  rt::PeriodicTimer timer(io, std::chrono::microseconds(period_us));
  long seen = 0;
  timer.start([&](const rt::Tick& tick) {
    const auto us = static_cast<std::size_t>(std::max<std::int64_t>(0, tick.latency_ns()) / 1000);
    ++histogram[std::min(us, kHistogramMaxUs)];
    if (++seen >= cycles) {
      timer.stop();
      io.stop();
    }
  });
  io.run();
}

// cyclictest's own loop (clock_nanosleep to an absolute deadline, then read
// the clock) in this process: tells what our wakeup path costs apart from
// what differs between this process and cyclictest's.
void bare_clock_nanosleep(long period_us, long cycles, Histogram& histogram) {
  const std::int64_t period_ns = period_us * 1000;
  std::int64_t deadline_ns = rt::monotonic_ns() + period_ns;
  for (long c = 0; c < cycles; ++c, deadline_ns += period_ns) {
    const timespec deadline = rt::to_timespec(deadline_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) continue;
    const auto us = static_cast<std::size_t>(std::max<std::int64_t>(0, rt::monotonic_ns() - deadline_ns) / 1000);
    ++histogram[std::min(us, kHistogramMaxUs)];
  }
}

// Runs cyclictest and adds its histogram; false when it cannot be run.
bool cyclictest(const std::string& binary, long period_us, long cycles, int priority, Histogram& histogram) {
  const std::string command = binary + " -q -m -t1 -p" + std::to_string(priority) + " -i" + std::to_string(period_us) +
                              " -l" + std::to_string(cycles) + " -h" + std::to_string(kHistogramMaxUs) + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return false;
  std::array<char, 256> line{};
  std::uint64_t counted = 0;
  while (std::fgets(line.data(), line.size(), pipe.get())) {
    unsigned long us = 0, count = 0;
    if (line[0] != '#' && std::sscanf(line.data(), "%lu %lu", &us, &count) == 2 && us <= kHistogramMaxUs) {
      histogram[us] += count;
      counted += count;
    }
    unsigned long overflows = 0;
    if (std::sscanf(line.data(), "# Histogram Overflows: %lu", &overflows) == 1) {
      histogram[kHistogramMaxUs] += overflows;
      counted += overflows;
    }
  }
  return counted > 0;
}

// cyclictest asks for no CPU wakeup latency (/dev/cpu_dma_latency = 0) while
// it runs, which keeps CPUs out of deep idle states during its rounds only.
// Held here for the whole run (the descriptor stays open until exit), every
// side measures under the same request. -1 when it cannot be held (not root).
int hold_zero_cpu_wakeup_latency() {
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const std::int32_t zero_us = 0;
  if (fd >= 0 && ::write(fd, &zero_us, sizeof zero_us) != sizeof zero_us) {
    ::close(fd);
    return -1;
  }
  return fd;
}

nlohmann::json stats(const Histogram& h) {
  std::uint64_t total = 0;
  for (auto c : h) total += c;
  auto percentile = [&](double p) {
    const auto target = static_cast<std::uint64_t>(p * static_cast<double>(total));
    std::uint64_t sum = 0;
    for (std::size_t us = 0; us < h.size(); ++us)
      if ((sum += h[us]) > target) return us;
    return h.size() - 1;
  };
  std::size_t max = 0;
  for (std::size_t us = 0; us < h.size(); ++us)
    if (h[us]) max = us;
  return {{"cycles", total}, {"p50_us", percentile(0.50)}, {"p99_us", percentile(0.99)}, {"max_us", max}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Wakeup latency of brake-gatewayd's periodic loop against cyclictest"};
  long period_us = 10000, cycles = 1000;
  int rounds = 3, priority = 80;
  std::string binary = "cyclictest";
  app.add_option("--period-us", period_us)->check(CLI::Range(100L, 1000000L));
  app.add_option("--cycles", cycles, "Cycles per round, each")->check(CLI::Range(10L, 10000000L));
  app.add_option("--rounds", rounds, "Alternations of the three sides")->check(CLI::Range(1, 1000));
  app.add_option("--priority", priority, "SCHED_FIFO priority of every side")->check(CLI::Range(1, 99));
  app.add_option("--cyclictest", binary, "cyclictest binary");
  CLI11_PARSE(app, argc, argv);

  for (const auto& warning : rt::apply_realtime({priority, -1, true})) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  const int cpu_latency_request = hold_zero_cpu_wakeup_latency();
  if (cpu_latency_request < 0)
    std::fprintf(stderr, "warning: cannot hold /dev/cpu_dma_latency at 0: cyclictest's own request favours it\n");
  Histogram mine(kHistogramMaxUs + 1), theirs(kHistogramMaxUs + 1), bare(kHistogramMaxUs + 1);
  for (int r = 0; r < rounds; ++r) {
    ours(period_us, cycles, mine);
    bare_clock_nanosleep(period_us, cycles, bare);
    if (!cyclictest(binary, period_us, cycles, priority, theirs)) {
      std::fprintf(stderr, "cannot run %s (Debian: rt-tests)\n", binary.c_str());
      return 1;
    }
  }
  const auto a = stats(mine), b = stats(theirs), c = stats(bare);
  auto p99_ratio = [](const nlohmann::json& x, const nlohmann::json& y) {
    return static_cast<double>(x["p99_us"].get<std::size_t>()) /
           std::max<double>(1.0, static_cast<double>(y["p99_us"].get<std::size_t>()));
  };
  // The goal's ratio, what our path adds to the same loop's in this process,
  // and the control: cyclictest's loop here against cyclictest itself.
  const nlohmann::json out = {{"period_us", period_us}, {"priority", priority}, {"rounds", rounds},
                              {"cpu_dma_latency_held", cpu_latency_request >= 0},
                              {"ours", a}, {"cyclictest", b}, {"clock_nanosleep_here", c},
                              {"p99_ratio", p99_ratio(a, b)},
                              {"p99_ratio_ours_to_clock_nanosleep_here", p99_ratio(a, c)},
                              {"p99_ratio_clock_nanosleep_here_to_cyclictest", p99_ratio(c, b)}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
