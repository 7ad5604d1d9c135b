// Wakeup latency of the daemon's periodic loop (runtime::PeriodicTimer, the
// very class brake-gatewayd runs on) against cyclictest at the same period
// and priority, alternating in one run, the same number of cycles each.
// Latency: time the handler starts minus the absolute deadline.
//   latency_vs_cyclictest [--period-us 10000] [--cycles 1000] [--rounds 3] [--priority 80] [--json]
#include <algorithm>
#include <array>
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
  app.add_option("--rounds", rounds, "Alternations of ours and cyclictest")->check(CLI::Range(1, 100));
  app.add_option("--priority", priority, "SCHED_FIFO priority of both")->check(CLI::Range(1, 99));
  app.add_option("--cyclictest", binary, "cyclictest binary");
  CLI11_PARSE(app, argc, argv);

  for (const auto& warning : rt::apply_realtime({priority, -1, true})) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  Histogram mine(kHistogramMaxUs + 1), theirs(kHistogramMaxUs + 1);
  for (int r = 0; r < rounds; ++r) {
    ours(period_us, cycles, mine);
    if (!cyclictest(binary, period_us, cycles, priority, theirs)) {
      std::fprintf(stderr, "cannot run %s (Debian: rt-tests)\n", binary.c_str());
      return 1;
    }
  }
  const auto a = stats(mine), b = stats(theirs);
  const double ratio = static_cast<double>(a["p99_us"].get<std::size_t>()) /
                       std::max<double>(1.0, static_cast<double>(b["p99_us"].get<std::size_t>()));
  const nlohmann::json out = {{"period_us", period_us}, {"priority", priority}, {"rounds", rounds},
                              {"ours", a}, {"cyclictest", b}, {"p99_ratio", ratio}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
