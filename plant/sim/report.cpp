#include "report.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace brake::plant {

std::string default_scenario_dir() {
  if (const char* dir = std::getenv("BRAKE_SCENARIO_DIR")) return dir;
  if (std::filesystem::is_directory(BRAKE_SOURCE_SCENARIO_DIR)) return BRAKE_SOURCE_SCENARIO_DIR;
  // Installed: PREFIX/bin/brake-sim next to PREFIX/share/brake-gateway/scenarios.
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return (exe.parent_path().parent_path() / "share/brake-gateway/scenarios").string();
}

nlohmann::json metrics_json(const std::string& scenario, const std::string& mode, const Metrics& m) {
  return {{"scenario", scenario},       {"mode", mode},
          {"avg_decel_diff", m.avg_decel_diff}, {"max_inst_decel_diff", m.max_inst_decel_diff},
          {"valve_actions", m.valve_actions},   {"stop_distance_m", m.stop_distance_m},
          {"stop_time_s", m.stop_time_s},       {"slide_time_s", m.slide_time_s},
          {"wsp_dumps", m.wsp_dumps},           {"stopped", m.stopped}};
}

std::string metrics_line(const std::string& scenario, const std::string& mode, const Metrics& m) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%s %s: avg_decel_diff %+.4f m/s^2, max_inst_decel_diff %+.4f m/s^2, valve_actions %u, "
                "stop %.1f m in %.1f s, slide %.1f s, wsp_dumps %u",
                scenario.c_str(), mode.c_str(), m.avg_decel_diff, m.max_inst_decel_diff, m.valve_actions,
                m.stop_distance_m, m.stop_time_s, m.slide_time_s, m.wsp_dumps);
  return line;
}

Metrics metrics_from_json(const nlohmann::json& j) {
  Metrics m;
  m.avg_decel_diff = j.value("avg_decel_diff", 0.0);
  m.max_inst_decel_diff = j.value("max_inst_decel_diff", 0.0);
  m.valve_actions = j.value("valve_actions", 0u);
  m.stop_distance_m = j.value("stop_distance_m", 0.0);
  m.stop_time_s = j.value("stop_time_s", 0.0);
  m.slide_time_s = j.value("slide_time_s", 0.0);
  m.wsp_dumps = j.value("wsp_dumps", 0u);
  m.stopped = j.value("stopped", false);
  return m;
}

void write_csv(const std::string& file, const std::vector<TracePoint>& trace) {
  std::ofstream out(file);
  out << "time_s,speed_mps,decel_mps2,target_decel_mps2,beta_hat,beta_hat_final\n";
  for (const auto& p : trace)
    out << p.time_s << "," << p.speed_mps << "," << p.decel_mps2 << "," << p.target_decel_mps2 << "," << p.beta_hat
        << "," << p.beta_hat_final << "\n";
}

std::vector<TracePoint> read_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file + ": cannot open");
  std::vector<TracePoint> trace;
  std::string line;
  std::getline(in, line);  // header
  for (int number = 2; std::getline(in, line); ++number) {
    TracePoint p{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &p.time_s, &p.speed_mps, &p.decel_mps2,
                    &p.target_decel_mps2, &p.beta_hat, &p.beta_hat_final) != 6)
      throw ScenarioError(file + ":" + std::to_string(number) + ": expected 6 numbers");
    trace.push_back(p);
  }
  return trace;
}

void write_plot(const std::string& file, const std::string& title, const std::vector<PlotSeries>& series) {
  std::ofstream(file) << deceleration_svg(title, series);
}

}  // namespace brake::plant
