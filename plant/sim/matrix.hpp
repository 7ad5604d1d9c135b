#pragma once
// The paper's matrix, its two modes and the adaptive one for every scenario, on all cores. The runs are
// independent and each is deterministic, so they go to worker threads and
// come back in matrix order: the same table for any number of threads.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

#include "brake/plant/lockstep.hpp"

namespace brake::plant {

struct MatrixRow {
  RunResult decel, nominal, adaptive;
};
inline constexpr std::size_t kMatrixModes = 3;

// How many threads run_matrix uses when asked for `requested`: 0 means one per core.
unsigned matrix_threads(unsigned requested = 0) noexcept;

// run(0) .. run(runs - 1), each once, on matrix_threads(threads) threads; each
// thread takes the next index until none is left, so a long run does not hold
// back the ones queued behind it. The first exception is rethrown once all are done.
void for_each_run(std::size_t runs, unsigned threads, const std::function<void(std::size_t)>& run);

// One row per scenario, in the order given, on matrix_threads(threads) threads.
std::vector<MatrixRow> run_matrix(const std::vector<Scenario>& scenarios, const config::GatewayConfig& config,
                                  bool keep_trace, unsigned threads = 0);

// Table 4's test groups: every row with a kind of test, on noise seeds 1..seeds.
std::vector<Scenario> table4_groups(const std::filesystem::path& scenario_dir, unsigned seeds);

// Paper Table 4: valve actions summed over every run of one kind of test
// (the paper sums 12 to 84 test groups per kind), decel over nominal.
struct ValveRate {
  std::string_view kind;
  std::uint64_t decel = 0, nominal = 0, adaptive = 0;
  double paper_rate = 0;
  double rate(std::uint64_t mode) const {
    return nominal ? static_cast<double>(mode) / static_cast<double>(nominal) - 1 : 0.0;
  }
  double rate() const { return rate(decel); }
};
// rows[i] is scenarios[i]'s; scenarios without a Table 4 kind are left out.
std::vector<ValveRate> valve_rates_by_kind(const std::vector<Scenario>& scenarios, const std::vector<MatrixRow>& rows);

}  // namespace brake::plant
