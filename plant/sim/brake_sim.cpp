// brake-sim: the plant and the daemon's controller in lockstep, no CAN.
//   brake-sim [--config FILE] --scenario NAME|FILE --mode nominal|decel|pi|adaptive [--json] [--csv FILE] [--plot FILE]
//   brake-sim [--config FILE] --all [--json] [--plot-dir DIR] [--jobs N]
//   brake-sim [--config FILE] --campaign NAME|FILE [--json] [--plot FILE.svg] [--worst DIR] [--jobs N]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <map>

#include "brake/plant/lockstep.hpp"
#include "campaign_report.hpp"
#include "heat_map_svg.hpp"
#include "matrix.hpp"
#include "paper_figures.hpp"
#include "report.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

void print_header() {
  std::printf("%-30s | %-38s | %-38s | %-28s\n", "", "avg decel diff", "max inst diff (from 8 s)", "valve actions");
  std::printf("%-30s | %7s %7s %7s %7s %7s | %7s %7s %7s %7s %7s | %4s %4s %4s %5s %5s\n", "scenario", "adapt", "decel",
              "nominal", "p.dec", "p.nom", "adapt", "decel", "nominal", "p.dec", "p.nom", "ada", "dec", "nom", "r.ada",
              "r.dec");
}

// One scenario's row; `adaptive` may be missing (runs recorded without it).
void print_row(const std::string& name, const bpl::Metrics& dm, const bpl::Metrics& nm, const bpl::Metrics* am) {
  const auto paper = bpl::paper_row(name);
  auto rate = [&](const bpl::Metrics& m) { return nm.valve_actions ? double(m.valve_actions) / nm.valve_actions - 1 : 0; };
  char pa_d[16] = "", pa_n[16] = "", pm_d[16] = "", pm_n[16] = "", a_avg[16] = "-", a_max[16] = "-", a_v[16] = "-",
       a_r[16] = "-";
  if (paper) {
    // Table 2 gives average decelerations, not differences: shown as given, with a '*'.
    std::snprintf(pa_d, sizeof pa_d, paper->average_is_absolute ? "%.3f*" : "%+.3f", paper->avg_decel);
    std::snprintf(pa_n, sizeof pa_n, paper->average_is_absolute ? "%.3f*" : "%+.3f", paper->avg_nominal);
    std::snprintf(pm_d, sizeof pm_d, "%+.3f", paper->max_decel);
    std::snprintf(pm_n, sizeof pm_n, "%+.3f", paper->max_nominal);
  }
  if (am) {
    std::snprintf(a_avg, sizeof a_avg, "%+.3f", am->avg_decel_diff);
    std::snprintf(a_max, sizeof a_max, "%+.3f", am->max_inst_decel_diff);
    std::snprintf(a_v, sizeof a_v, "%u", am->valve_actions);
    std::snprintf(a_r, sizeof a_r, "%+.0f%%", 100 * rate(*am));
  }
  std::printf("%-30s | %7s %+7.3f %+7.3f %7s %7s | %7s %+7.3f %+7.3f %7s %7s | %4s %4u %4u %5s %+4.0f%%\n", name.c_str(),
              a_avg, dm.avg_decel_diff, nm.avg_decel_diff, pa_d, pa_n, a_max, dm.max_inst_decel_diff,
              nm.max_inst_decel_diff, pm_d, pm_n, a_v, dm.valve_actions, nm.valve_actions, a_r, 100 * rate(dm));
}

void print_footer() {
  std::printf("* Table 2 reports the average deceleration itself. p.: the paper's. Valve rate: over nominal (paper "
              "Table 4: at most +36%%).\n");
}

void print_valve_rates(const std::vector<bpl::ValveRate>& table) {
  std::printf("\n%-30s | %5s %5s %5s | %5s %5s | %5s\n", "Table 4: valve actions by kind", "ada", "dec", "nom", "r.ada",
              "r.dec", "paper");
  for (const auto& v : table)
    std::printf("%-30s | %5llu %5llu %5llu | %+4.0f%% %+4.0f%% | %+4.0f%%\n", std::string(v.kind).c_str(),
                static_cast<unsigned long long>(v.adaptive), static_cast<unsigned long long>(v.decel),
                static_cast<unsigned long long>(v.nominal), 100 * v.rate(v.adaptive), 100 * v.rate(), 100 * v.paper_rate);
}

int run_all(const std::filesystem::path& dir, const std::string& config_file, bool json, const std::string& plot_dir,
            unsigned jobs) {
  const auto config = bpl::load_train(config_file);
  std::vector<bpl::Scenario> scenarios;
  for (const auto name : bpl::kPaperMatrix) {
    scenarios.push_back(bpl::find_scenario(std::string(name), dir));
    bpl::check_train(scenarios.back(), config_file);
  }
  const bool plot = !plot_dir.empty();
  jobs = bpl::matrix_threads(jobs);
  const auto start = std::chrono::steady_clock::now();
  const auto rows = bpl::run_matrix(scenarios, config, plot, jobs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!json) print_header();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& name = scenarios[i].name;
    const auto& [d, n, a] = rows[i];
    if (plot)
      bpl::write_plot(plot_dir + "/" + name + ".svg", name + " (" + scenarios[i].paper_reference + ")",
                      {{"decel", &d.trace}, {"nominal", &n.trace}, {"adaptive", &a.trace}});
    if (json) {
      std::cout << bpl::run_json(name, "decel", d).dump() << "\n" << bpl::run_json(name, "nominal", n).dump() << "\n"
                << bpl::run_json(name, "adaptive", a).dump() << "\n";
      continue;
    }
    print_row(name, d.metrics, n.metrics, &a.metrics);
  }
  if (!json) {
    print_footer();
    print_valve_rates(bpl::valve_rates_by_kind(scenarios, rows));
    std::printf("matrix: %zu scenarios x %zu modes in %.2f s wall on %u threads\n", rows.size(), bpl::kMatrixModes,
                wall, jobs);
  }
  return 0;
}

int run_campaign(const std::string& name_or_file, const std::string& config_file, const std::string& scenario_dir,
                 bool json, const std::string& plot, const std::string& worst_dir, unsigned jobs) {
  const auto train = bpl::load_train(config_file);
  std::filesystem::path file(name_or_file);
  if (!std::filesystem::is_regular_file(file)) file = std::filesystem::path(bpl::default_campaign_dir()) / (name_or_file + ".toml");
  const auto campaign = bpl::load_campaign(file, scenario_dir, train);
  for (const auto& base : campaign.bases) bpl::check_train(bpl::load_scenario(base.file), config_file);
  if (!plot.empty() && campaign.plot_x.empty())
    throw bpl::ScenarioError(file.string() + ": --plot needs [plot] x and y (two grid parameters)");
  jobs = bpl::matrix_threads(jobs);
  const auto start = std::chrono::steady_clock::now();
  const auto results = bpl::run_campaign(campaign, train, jobs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto metrics = bpl::metrics_of(results);
  const auto summary = bpl::summarise(campaign, metrics);
  if (json) {
    for (std::size_t i = 0; i < results.size(); ++i) std::cout << bpl::campaign_run_json(campaign, i, results[i]).dump() << "\n";
  } else {
    std::printf("campaign %s: %zu base scenario(s) x %zu combination(s) x %zu draw(s) x %zu seed(s) x %zu mode(s) = "
                "%zu runs in %.1f s on %u threads (%.0f runs/s)\n\n",
                campaign.name.c_str(), campaign.bases.size(), campaign.combinations(), campaign.draws,
                campaign.seeds.size(), campaign.modes.size(), results.size(), wall, jobs,
                static_cast<double>(results.size()) / wall);
    bpl::print_campaign_summary(std::cout, campaign, summary, bpl::tally_supervision(campaign, results));
  }
  if (!plot.empty()) {
    std::ofstream(plot) << bpl::heat_map_svg("campaign " + campaign.name,
                                             bpl::heat_map(campaign, metrics, campaign.plot_x, campaign.plot_y));
  }
  if (!worst_dir.empty())
    for (const auto& f : bpl::write_worst_cases(worst_dir, campaign, summary)) std::cerr << "worst case: " << f.string() << "\n";
  return 0;
}

// Rows from other runs' metrics (brake-plant --json over CAN), one line per
// run; a scenario gets a row when both its decel and nominal runs are there.
int print_rows_from(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw bpl::ScenarioError(file + ": cannot open");
  std::map<std::string, std::map<std::string, bpl::Metrics>> runs;
  std::vector<std::string> order;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("scenario") || !j.contains("mode"))
      throw bpl::ScenarioError(file + ":" + std::to_string(number) + ": not a metrics object");
    const auto name = j["scenario"].get<std::string>();
    if (!runs.count(name)) order.push_back(name);
    runs[name][j["mode"].get<std::string>()] = bpl::metrics_from_json(j);
  }
  print_header();
  for (const auto& name : order) {
    const auto& modes = runs[name];
    if (modes.count("decel") && modes.count("nominal"))
      print_row(name, modes.at("decel"), modes.at("nominal"), modes.count("adaptive") ? &modes.at("adaptive") : nullptr);
  }
  print_footer();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brake-sim: the train model and the gateway's controller in lockstep, without CAN", "brake-sim"};
  app.set_version_flag("--version", BRAKE_VERSION);
  std::string scenario_name, mode_text = "decel", csv, plot, plot_dir, config_file, campaign, worst_dir;
  std::string scenario_dir = bpl::default_scenario_dir();
  bool all = false, json = false;
  unsigned jobs = 0;
  app.add_option("--scenario", scenario_name, "Scenario name (in --scenario-dir) or a scenario file");
  app.add_option("--config", config_file,
                 "Simulate the train of this brake-gatewayd configuration (default: the paper's test train)");
  app.add_option("--mode", mode_text, "Control mode")
      ->check(CLI::IsMember(std::vector<std::string>(bc::kModeNames.begin(), bc::kModeNames.end())));
  app.add_flag("--all", all, "Run every paper scenario in nominal, decel and adaptive modes");
  app.add_option("--campaign", campaign, "Run a campaign (name in plant/campaigns or a file) and summarise it");
  app.add_option("--worst", worst_dir, "With --campaign: write each mode's worst case of each metric as a scenario here");
  app.add_flag("--json", json, "One JSON object per run");
  app.add_option("--csv", csv, "Write the trace of the run as CSV");
  app.add_option("--plot", plot,
                 "Write an SVG plot of deceleration against time for every mode; with --campaign, its heat map");
  app.add_option("--plot-dir", plot_dir, "With --all: one SVG per scenario in this directory");
  app.add_option("--jobs", jobs, "With --all: runs at once (default: one per core)")->check(CLI::NonNegativeNumber);
  app.add_option("--scenario-dir", scenario_dir, "Where scenario names are looked up");
  std::string rows_from;
  std::vector<std::string> plot_traces;
  app.add_option("--rows-from", rows_from, "Print the table for runs in this file (JSON lines, e.g. brake-plant --json)");
  app.add_option("--plot-trace", plot_traces, "LABEL=CSV: with --plot, plot these traces (brake-plant --csv) instead");
  CLI11_PARSE(app, argc, argv);
  try {
    if (all) return run_all(scenario_dir, config_file, json, plot_dir, jobs);
    if (!campaign.empty()) return run_campaign(campaign, config_file, scenario_dir, json, plot, worst_dir, jobs);
    if (!rows_from.empty()) return print_rows_from(rows_from);
    if (!plot_traces.empty()) {
      if (plot.empty()) throw bpl::ScenarioError("--plot-trace needs --plot FILE");
      std::vector<std::vector<bpl::TracePoint>> traces;
      std::vector<std::string> labels;
      for (const auto& t : plot_traces) {
        const auto eq = t.find('=');
        if (eq == std::string::npos) throw bpl::ScenarioError(t + ": expected LABEL=CSV");
        labels.push_back(t.substr(0, eq));
        traces.push_back(bpl::read_csv(t.substr(eq + 1)));
      }
      std::vector<bpl::PlotSeries> series;
      for (std::size_t i = 0; i < traces.size(); ++i) series.push_back({labels[i], &traces[i]});
      bpl::write_plot(plot, scenario_name.empty() ? "deceleration" : scenario_name, series);
      return 0;
    }
    if (scenario_name.empty()) {
      std::cerr << "brake-sim: give --scenario NAME|FILE or --all\n";
      return 2;
    }
    const auto scenario = bpl::find_scenario(scenario_name, scenario_dir);
    const auto mode = *bc::mode_from_name(mode_text);
    bpl::check_train(scenario, config_file);
    const auto config = bpl::load_train(config_file);
    const auto run = bpl::run_lockstep(scenario, mode, config, !csv.empty() || !plot.empty());
    if (!csv.empty()) bpl::write_csv(csv, run.trace);
    if (!plot.empty()) {
      const auto n = bpl::run_lockstep(scenario, bc::Mode::nominal, config, true);
      const auto d = bpl::run_lockstep(scenario, bc::Mode::decel, config, true);
      const auto p = bpl::run_lockstep(scenario, bc::Mode::pi, config, true);
      const auto a = bpl::run_lockstep(scenario, bc::Mode::adaptive, config, true);
      bpl::write_plot(plot, scenario.name + " (" + scenario.paper_reference + ")",
                      {{"decel", &d.trace}, {"nominal", &n.trace}, {"pi", &p.trace}, {"adaptive", &a.trace}});
    }
    const auto& m = run.metrics;
    if (json) {
      std::cout << bpl::run_json(scenario.name, mode_text, run).dump() << "\n";
    } else {
      std::cout << bpl::metrics_line(scenario.name, mode_text, m) << "\n";
    }
    return m.stopped ? 0 : 3;
  } catch (const bpl::ScenarioError& e) {
    std::cerr << "brake-sim: " << e.what() << "\n";
    return 2;
  }
}
