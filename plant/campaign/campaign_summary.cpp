#include "brake/plant/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace brake::plant {
namespace {

// The nearest-rank percentile of sorted values: the smallest value with at least p % at or below it.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

std::size_t grid_index(const Campaign& c, const std::string& key) {
  for (std::size_t g = 0; g < c.grid.size(); ++g)
    if (c.grid[g].key == key) return g;
  throw std::invalid_argument(key + " is not a grid parameter of " + c.name);
}

}  // namespace

std::vector<ModeSummary> summarise(const Campaign& campaign, const std::vector<Metrics>& results) {
  std::vector<ModeSummary> out;
  for (const auto mode : campaign.modes) {
    ModeSummary s;
    s.mode = mode;
    std::vector<std::size_t> runs;
    for (std::size_t i = 0; i < results.size(); ++i)
      if (campaign.run(i).mode == mode) runs.push_back(i);
    s.runs = runs.size();
    for (const auto i : runs) s.not_stopped += results[i].stopped ? 0 : 1;
    for (std::size_t k = 0; k < kCampaignMetrics.size(); ++k) {
      std::vector<double> magnitudes;
      auto& d = s.metrics[k];
      for (const auto i : runs) {
        const double v = kCampaignMetrics[k].of(results[i]);
        magnitudes.push_back(std::abs(v));
        if (magnitudes.size() == 1 || std::abs(v) > std::abs(d.worst)) d.worst = v, d.worst_run = i;
      }
      std::sort(magnitudes.begin(), magnitudes.end());
      d.p50 = percentile(magnitudes, 50);
      d.p95 = percentile(magnitudes, 95);
      d.p99 = percentile(magnitudes, 99);
    }
    out.push_back(s);
  }
  return out;
}

HeatMap heat_map(const Campaign& campaign, const std::vector<Metrics>& results, const std::string& x_key,
                 const std::string& y_key) {
  const std::size_t gx = grid_index(campaign, x_key), gy = grid_index(campaign, y_key);
  HeatMap h;
  h.x_key = x_key;
  h.y_key = y_key;
  for (const auto& [g, labels] : {std::pair{gx, &h.x_values}, std::pair{gy, &h.y_values}})
    for (std::size_t v = 0; v < campaign.grid[g].values.size(); ++v) labels->push_back(campaign.grid_text(g, v));
  h.modes = campaign.modes;
  h.cells.assign(h.modes.size(), std::vector<std::vector<double>>(h.y_values.size(), std::vector<double>(h.x_values.size(), 0.0)));
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto run = campaign.run(i);
    const auto m = static_cast<std::size_t>(std::find(h.modes.begin(), h.modes.end(), run.mode) - h.modes.begin());
    double& cell = h.cells[m][campaign.grid_value(run, gy)][campaign.grid_value(run, gx)];
    cell = std::max(cell, std::abs(results[i].max_inst_decel_diff));
  }
  return h;
}

}  // namespace brake::plant
