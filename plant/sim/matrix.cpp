#include "matrix.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "paper_figures.hpp"

namespace brake::plant {

unsigned matrix_threads(unsigned requested) noexcept {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

void for_each_run(std::size_t runs, unsigned threads, const std::function<void(std::size_t)>& run) {
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < runs;) {
      try {
        run(k);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  threads = matrix_threads(threads);
  {
    std::vector<std::jthread> helpers;
    for (unsigned t = 1; t < threads && t < runs; ++t) helpers.emplace_back(worker);
    worker();
  }
  if (failure) std::rethrow_exception(failure);
}

std::vector<MatrixRow> run_matrix(const std::vector<Scenario>& scenarios, const config::GatewayConfig& config,
                                  bool keep_trace, unsigned threads) {
  std::vector<MatrixRow> rows(scenarios.size());
  for_each_run(kMatrixModes * scenarios.size(), threads, [&](std::size_t k) {
    auto& row = rows[k / kMatrixModes];
    const auto& s = scenarios[k / kMatrixModes];
    switch (k % kMatrixModes) {
      case 0: row.decel = run_lockstep(s, control::Mode::decel, config, keep_trace); break;
      case 1: row.nominal = run_lockstep(s, control::Mode::nominal, config, keep_trace); break;
      default: row.adaptive = run_lockstep(s, control::Mode::adaptive, config, keep_trace); break;
    }
  });
  return rows;
}

std::vector<Scenario> table4_groups(const std::filesystem::path& scenario_dir, unsigned seeds) {
  std::vector<Scenario> scenarios;
  for (unsigned seed = 1; seed <= seeds; ++seed)
    for (const auto& row : kPaperRows) {
      if (row.test_kind.empty()) continue;
      scenarios.push_back(find_scenario(std::string(row.scenario), scenario_dir));
      scenarios.back().seed = seed;
    }
  return scenarios;
}

std::vector<ValveRate> valve_rates_by_kind(const std::vector<Scenario>& scenarios, const std::vector<MatrixRow>& rows) {
  std::vector<ValveRate> table;
  for (std::size_t i = 0; i < scenarios.size() && i < rows.size(); ++i) {
    const auto paper = paper_row(scenarios[i].name);
    if (!paper || paper->test_kind.empty()) continue;
    auto kind = std::find_if(table.begin(), table.end(), [&](const ValveRate& v) { return v.kind == paper->test_kind; });
    if (kind == table.end()) kind = table.insert(table.end(), ValveRate{paper->test_kind, 0, 0, 0, paper->valve_rate});
    kind->decel += rows[i].decel.metrics.valve_actions;
    kind->nominal += rows[i].nominal.metrics.valve_actions;
    kind->adaptive += rows[i].adaptive.metrics.valve_actions;
  }
  return table;
}

}  // namespace brake::plant
