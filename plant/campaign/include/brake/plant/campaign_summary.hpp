#pragma once
// A campaign's results, per mode: the distribution of each metric (p50, p95,
// p99 of its magnitude, the worst with its sign and its run), and the heat map
// of the worst |max instantaneous difference| over two grid parameters. Pure.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "brake/plant/campaign.hpp"
#include "brake/plant/metrics.hpp"

namespace brake::plant {

struct CampaignMetric {
  std::string_view name;  // as in the JSON
  double (*of)(const Metrics&);
};
inline constexpr std::array<CampaignMetric, 6> kCampaignMetrics{{
    {"max_inst_decel_diff", [](const Metrics& m) { return m.max_inst_decel_diff; }},
    {"max_inst_decel_diff_after_buildup", [](const Metrics& m) { return m.max_inst_decel_diff_after_buildup; }},
    {"avg_decel_diff", [](const Metrics& m) { return m.avg_decel_diff; }},
    {"max_inst_decel_diff_jerk_limited", [](const Metrics& m) { return m.max_inst_decel_diff_jerk_limited; }},
    {"stop_distance_error_pct", [](const Metrics& m) { return m.stop_distance_error_pct; }},
    {"valve_actions", [](const Metrics& m) { return static_cast<double>(m.valve_actions); }},
}};

struct Distribution {
  double p50 = 0, p95 = 0, p99 = 0;  // of the magnitude, nearest rank
  double worst = 0;                  // the largest magnitude, with its sign
  std::size_t worst_run = 0;
};

struct ModeSummary {
  control::Mode mode = control::Mode::decel;
  std::size_t runs = 0;
  std::size_t not_stopped = 0;
  std::array<Distribution, kCampaignMetrics.size()> metrics{};
};

// results[i] is the campaign's run i. One summary per mode, in the campaign's order.
std::vector<ModeSummary> summarise(const Campaign& campaign, const std::vector<Metrics>& results);

struct HeatMap {
  std::string x_key, y_key;
  std::vector<std::string> x_values, y_values;
  // Per mode, cells[y][x]: the worst |max_inst_decel_diff| of the runs with those two values.
  std::vector<control::Mode> modes;
  std::vector<std::vector<std::vector<double>>> cells;
};
// Over the grid parameters x_key and y_key (both must be grid keys).
HeatMap heat_map(const Campaign& campaign, const std::vector<Metrics>& results, const std::string& x_key,
                 const std::string& y_key);

}  // namespace brake::plant
