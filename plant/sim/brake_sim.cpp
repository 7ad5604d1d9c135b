// brake-sim: the plant and the daemon's controller in lockstep, no CAN.
//   brake-sim --scenario NAME|FILE --mode nominal|decel|pi [--json] [--csv FILE] [--plot FILE]
//   brake-sim --all [--json] [--plot-dir DIR]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "brake/plant/lockstep.hpp"
#include "paper_figures.hpp"
#include "report.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

const std::vector<std::string> kMatrix = {
    "table2-full-service-pneumatic", "table2-fast-blended", "friction-0.5", "friction-speed", "uphill-25",
    "ramp-varying", "load-aw3-reported-aw0-actual", "pressure-sensor-5pct", "ed-feedback-10pct", "combined",
    "antiskid-low-adhesion", "ato-1", "ato-2"};

int run_all(const std::filesystem::path& dir, bool json, const std::string& plot_dir) {
  const auto config = bc::paper_test_train();
  const auto start = std::chrono::steady_clock::now();
  if (!json) {
    std::printf("%-30s | %-21s | %-21s | %-21s | %-21s | %-17s\n", "", "avg decel diff", "", "max inst diff", "",
                "valve actions");
    std::printf("%-30s | %10s %10s | %10s %10s | %10s %10s | %10s %10s | %5s %5s %5s\n", "scenario", "decel",
                "nominal", "paper dec", "paper nom", "decel", "nominal", "paper dec", "paper nom", "dec", "nom",
                "rate");
  }
  for (const auto& name : kMatrix) {
    const auto scenario = bpl::find_scenario(name, dir);
    const bool plot = !plot_dir.empty();
    const auto d = bpl::run_lockstep(scenario, bc::Mode::decel, config, plot);
    const auto n = bpl::run_lockstep(scenario, bc::Mode::nominal, config, plot);
    if (plot)
      bpl::write_plot(plot_dir + "/" + name + ".svg", name + " (" + scenario.paper_reference + ")",
                 {{"decel", &d.trace}, {"nominal", &n.trace}});
    if (json) {
      std::cout << bpl::metrics_json(name, "decel", d.metrics).dump() << "\n"
                << bpl::metrics_json(name, "nominal", n.metrics).dump() << "\n";
      continue;
    }
    const auto paper = bpl::paper_row(name);
    const auto& dm = d.metrics;
    const auto& nm = n.metrics;
    const double rate = nm.valve_actions ? double(dm.valve_actions) / nm.valve_actions - 1 : 0;
    char paper_avg_d[16] = "", paper_avg_n[16] = "", paper_max_d[16] = "", paper_max_n[16] = "";
    if (paper) {
      // Table 2 gives average decelerations, not differences: shown as given, with a '*'.
      std::snprintf(paper_avg_d, sizeof paper_avg_d, paper->average_is_absolute ? "%.3f*" : "%+.3f", paper->avg_decel);
      std::snprintf(paper_avg_n, sizeof paper_avg_n, paper->average_is_absolute ? "%.3f*" : "%+.3f", paper->avg_nominal);
      std::snprintf(paper_max_d, sizeof paper_max_d, "%+.3f", paper->max_decel);
      std::snprintf(paper_max_n, sizeof paper_max_n, "%+.3f", paper->max_nominal);
    }
    std::printf("%-30s | %+10.3f %+10.3f | %10s %10s | %+10.3f %+10.3f | %10s %10s | %5u %5u %+4.0f%%\n", name.c_str(),
                dm.avg_decel_diff, nm.avg_decel_diff, paper_avg_d, paper_avg_n, dm.max_inst_decel_diff,
                nm.max_inst_decel_diff, paper_max_d, paper_max_n, dm.valve_actions, nm.valve_actions, 100 * rate);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!json)
    std::printf("* Table 2 reports the average deceleration itself. Valve rate: decel over nominal (paper Table 4: at "
                "most +36%%).\nmatrix: %zu scenarios x 2 modes in %.2f s wall\n",
                kMatrix.size(), wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brake-sim: the train model and the gateway's controller in lockstep, without CAN"};
  std::string scenario_name, mode_text = "decel", csv, plot, plot_dir;
  std::string scenario_dir = bpl::default_scenario_dir();
  bool all = false, json = false;
  app.add_option("--scenario", scenario_name, "Scenario name (in --scenario-dir) or a scenario file");
  app.add_option("--mode", mode_text, "Control mode")->check(CLI::IsMember({"nominal", "decel", "pi"}));
  app.add_flag("--all", all, "Run every paper scenario in nominal and decel modes");
  app.add_flag("--json", json, "One JSON object per run");
  app.add_option("--csv", csv, "Write the trace of the run as CSV");
  app.add_option("--plot", plot, "Write an SVG plot of deceleration against time for all three modes");
  app.add_option("--plot-dir", plot_dir, "With --all: one SVG per scenario in this directory");
  app.add_option("--scenario-dir", scenario_dir, "Where scenario names are looked up");
  CLI11_PARSE(app, argc, argv);
  try {
    if (all) return run_all(scenario_dir, json, plot_dir);
    if (scenario_name.empty()) {
      std::cerr << "brake-sim: give --scenario NAME|FILE or --all\n";
      return 2;
    }
    const auto scenario = bpl::find_scenario(scenario_name, scenario_dir);
    const auto mode = mode_text == "nominal" ? bc::Mode::nominal : mode_text == "pi" ? bc::Mode::pi : bc::Mode::decel;
    const auto config = bc::paper_test_train();
    const auto run = bpl::run_lockstep(scenario, mode, config, !csv.empty() || !plot.empty());
    if (!csv.empty()) bpl::write_csv(csv, run.trace);
    if (!plot.empty()) {
      const auto n = bpl::run_lockstep(scenario, bc::Mode::nominal, config, true);
      const auto d = bpl::run_lockstep(scenario, bc::Mode::decel, config, true);
      const auto p = bpl::run_lockstep(scenario, bc::Mode::pi, config, true);
      bpl::write_plot(plot, scenario.name + " (" + scenario.paper_reference + ")",
                 {{"decel", &d.trace}, {"nominal", &n.trace}, {"pi", &p.trace}});
    }
    const auto& m = run.metrics;
    if (json) {
      std::cout << bpl::metrics_json(scenario.name, mode_text, m).dump() << "\n";
    } else {
      std::cout << bpl::metrics_line(scenario.name, mode_text, m) << "\n";
    }
    return m.stopped ? 0 : 3;
  } catch (const bpl::ScenarioError& e) {
    std::cerr << "brake-sim: " << e.what() << "\n";
    return 2;
  }
}
