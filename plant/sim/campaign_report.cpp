#include "campaign_report.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "matrix.hpp"
#include "report.hpp"

namespace brake::plant {
namespace {

// The headline metrics whose worst cases are listed and written; valve actions are not an error.
constexpr std::size_t kWorstCaseMetrics = kCampaignMetrics.size() - 1;

std::string run_text(const Campaign& c, std::size_t index) {
  const auto run = c.run(index);
  std::string text = c.bases[run.base].name + ", seed " + std::to_string(run.seed);
  for (const auto& [key, value] : c.parameters(run)) text += ", " + key + " = " + value;
  return text;
}

}  // namespace

std::vector<RunResult> run_campaign(const Campaign& campaign, const config::GatewayConfig& train, unsigned threads) {
  std::vector<RunResult> results(campaign.runs());
  for_each_run(results.size(), threads, [&](std::size_t i) {
    const auto run = campaign.run(i);
    results[i] = run_lockstep(campaign.scenario(run), run.mode, train);
  });
  return results;
}

std::vector<Metrics> metrics_of(const std::vector<RunResult>& results) {
  std::vector<Metrics> metrics;
  metrics.reserve(results.size());
  for (const auto& r : results) metrics.push_back(r.metrics);
  return metrics;
}

std::vector<SupervisionTally> tally_supervision(const Campaign& campaign, const std::vector<RunResult>& results) {
  std::vector<SupervisionTally> tallies;
  for (const auto mode : campaign.modes) tallies.push_back({.mode = mode});
  for (std::size_t i = 0; i < results.size() && i < campaign.runs(); ++i) {
    const auto mode = campaign.run(i).mode;
    auto t = std::find_if(tallies.begin(), tallies.end(), [&](const auto& x) { return x.mode == mode; });
    if (t == tallies.end()) continue;
    const auto& r = results[i];
    t->faulty += std::popcount(r.bogies_faulty);
    t->found += std::popcount(static_cast<std::uint16_t>(r.bogies_faulty & r.bogies_failed));
    t->failed_not_faulty += std::popcount(static_cast<std::uint16_t>(r.bogies_failed & ~r.bogies_faulty));
  }
  return tallies;
}

void print_campaign_summary(std::ostream& out, const Campaign& c, const std::vector<ModeSummary>& summary,
                            const std::vector<SupervisionTally>& supervision) {
  char line[512];
  std::snprintf(line, sizeof line, "%-36s", "metric: p50 / p95 / p99 of |x|, worst");
  out << line;
  for (const auto& s : summary) {
    std::snprintf(line, sizeof line, " | %-38s", std::string(control::mode_name(s.mode)).c_str());
    out << line;
  }
  out << "\n";
  for (std::size_t k = 0; k < kCampaignMetrics.size(); ++k) {
    const bool count = kCampaignMetrics[k].name == "valve_actions";
    std::snprintf(line, sizeof line, "%-36s", std::string(kCampaignMetrics[k].name).c_str());
    out << line;
    for (const auto& s : summary) {
      const auto& d = s.metrics[k];
      std::snprintf(line, sizeof line, count ? " | %8.0f %8.0f %8.0f %10.0f  " : " | %8.3f %8.3f %8.3f %+10.3f  ",
                    d.p50, d.p95, d.p99, d.worst);
      out << line;
    }
    out << "\n";
  }
  std::snprintf(line, sizeof line, "%-36s", "runs, of them not stopped");
  out << line;
  for (const auto& s : summary) {
    std::snprintf(line, sizeof line, " | %8zu %8zu %21s", s.runs, s.not_stopped, "");
    out << line;
  }
  std::snprintf(line, sizeof line, "\n%-36s", "faulty bogies, of them failed");
  out << line;
  for (const auto& t : supervision) {
    std::snprintf(line, sizeof line, " | %8u %8u %21s", t.faulty, t.found, "");
    out << line;
  }
  std::snprintf(line, sizeof line, "\n%-36s", "bogies failed, not faulty");
  out << line;
  for (const auto& t : supervision) {
    std::snprintf(line, sizeof line, " | %8u %30s", t.failed_not_faulty, "");
    out << line;
  }
  out << "\n\nworst cases:\n";
  for (const auto& s : summary)
    for (std::size_t k = 0; k < kWorstCaseMetrics; ++k) {
      const auto& d = s.metrics[k];
      std::snprintf(line, sizeof line, "  %-7s %-34s %+8.3f  run %zu: ", std::string(control::mode_name(s.mode)).c_str(),
                    std::string(kCampaignMetrics[k].name).c_str(), d.worst, d.worst_run);
      out << line << run_text(c, d.worst_run) << "\n";
    }
}

nlohmann::json campaign_run_json(const Campaign& c, std::size_t index, const RunResult& result) {
  const auto run = c.run(index);
  auto j = run_json(c.bases[run.base].name, std::string(control::mode_name(run.mode)), result);
  j["run"] = index;
  j["seed"] = run.seed;
  auto& parameters = j["parameters"] = nlohmann::json::object();
  for (const auto& [key, value] : c.parameters(run)) parameters[key] = value;
  return j;
}

std::vector<std::filesystem::path> write_worst_cases(const std::filesystem::path& dir, const Campaign& c,
                                                     const std::vector<ModeSummary>& summary) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files;
  for (const auto& s : summary)
    for (std::size_t k = 0; k < kWorstCaseMetrics; ++k) {
      const std::size_t index = s.metrics[k].worst_run;
      const auto run = c.run(index);
      auto table = c.scenario_table(run);
      const std::string name = c.name + "-" + std::string(control::mode_name(s.mode)) + "-" +
                               std::string(kCampaignMetrics[k].name);
      table.insert_or_assign("name", name);
      table.insert_or_assign("description", "Run " + std::to_string(index) + " of campaign " + c.name + " (" +
                                                run_text(c, index) + "): its worst " +
                                                std::string(kCampaignMetrics[k].name) + " in mode " +
                                                std::string(control::mode_name(s.mode)));
      // Written elsewhere than its base, the scenario names its train by an absolute path.
      if (auto* train = table.at_path("train.config").as_string())
        *train = std::filesystem::absolute(c.bases[run.base].file.parent_path() / train->get()).string();
      // Short numbers where they read back as the same document, else every digit: the rerun must be this run.
      std::ostringstream text;
      text << toml::toml_formatter(table, readable_toml());
      if (toml::parse(text.str()) != table) {
        text.str("");
        text << toml::toml_formatter(table);
      }
      files.push_back(dir / (name + ".toml"));
      std::ofstream(files.back()) << text.str() << "\n";
    }
  return files;
}

}  // namespace brake::plant
