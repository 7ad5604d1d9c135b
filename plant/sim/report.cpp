#include "report.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "brake/proto/catalogue.hpp"

namespace brake::plant {

namespace {

// $VARIABLE, else plant/FOLDER of the source tree this was built from, else
// PREFIX/share/brake-gateway/FOLDER beside the installed PREFIX/bin/brake-sim.
std::string data_dir(const char* variable, const std::string& folder) {
  if (const char* dir = std::getenv(variable)) return dir;
  const auto source = std::filesystem::path(BRAKE_SOURCE_PLANT_DIR) / folder;
  if (std::filesystem::is_directory(source)) return source.string();
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return (exe.parent_path().parent_path() / "share/brake-gateway" / folder).string();
}

}  // namespace

std::string default_scenario_dir() { return data_dir("BRAKE_SCENARIO_DIR", "scenarios"); }
std::string default_campaign_dir() { return data_dir("BRAKE_CAMPAIGN_DIR", "campaigns"); }

config::GatewayConfig load_train(const std::string& file) {
  return file.empty() ? config::GatewayConfig{} : config::load_gateway_config(file);
}

void check_train(const Scenario& scenario, const std::string& config_file) {
  if (config_file.empty() || scenario.train_config.empty()) return;
  std::error_code error;
  if (std::filesystem::equivalent(scenario.train_config, config_file, error)) return;
  throw ScenarioError(scenario.file + ": train.config is " + scenario.train_config.string() + ", not --config " +
                      config_file);
}

nlohmann::json metrics_json(const std::string& scenario, const std::string& mode, const Metrics& m) {
  return {{"scenario", scenario},
          {"mode", mode},
          {"avg_decel_diff", m.avg_decel_diff},
          {"max_inst_decel_diff", m.max_inst_decel_diff},
          {"max_inst_decel_diff_after_buildup", m.max_inst_decel_diff_after_buildup},
          {"avg_decel_diff_jerk_limited", m.avg_decel_diff_jerk_limited},
          {"max_inst_decel_diff_jerk_limited", m.max_inst_decel_diff_jerk_limited},
          {"valve_actions", m.valve_actions},
          {"stop_distance_m", m.stop_distance_m},
          {"stop_distance_error_m", m.stop_distance_error_m},
          {"stop_distance_error_pct", m.stop_distance_error_pct},
          {"stop_time_s", m.stop_time_s},
          {"slide_time_s", m.slide_time_s},
          {"wsp_dumps", m.wsp_dumps},
          {"stopped", m.stopped},
          {"held_drift_m", m.held_drift_m},
          {"rolled_back_m", m.rolled_back_m},
          {"end_speed_mps", m.end_speed_mps}};
}

std::string metrics_line(const std::string& scenario, const std::string& mode, const Metrics& m) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%s %s: avg_decel_diff %+.4f m/s^2, max_inst_decel_diff %+.4f m/s^2 (after build-up %+.4f), "
                "valve_actions %u, stop %.1f m (%+.1f m, %+.2f %% against the ideal train) in %.1f s, slide %.1f s, "
                "wsp_dumps %u",
                scenario.c_str(), mode.c_str(), m.avg_decel_diff, m.max_inst_decel_diff,
                m.max_inst_decel_diff_after_buildup, m.valve_actions, m.stop_distance_m, m.stop_distance_error_m,
                m.stop_distance_error_pct, m.stop_time_s, m.slide_time_s, m.wsp_dumps);
  return line;
}

nlohmann::json run_json(const std::string& scenario, const std::string& mode, const RunResult& run) {
  auto j = metrics_json(scenario, mode, run.metrics);
  auto& faults = j["faults"] = nlohmann::json::array();
  for (const auto& bit : proto::kFaultBitNames)
    if (run.faults_raised & (1u << bit.value)) faults.push_back(bit.name);
  j["failed_bogies"] = run.bogies_failed;
  j["faulty_bogies"] = run.bogies_faulty;
  j["tripped_ed_cars"] = run.ed_cars_tripped;
  j["holding_brake"] = run.holding_brake;
  j["holding_at_end"] = run.holding_at_end;
  j["rollback"] = run.rollback;
  return j;
}

Metrics metrics_from_json(const nlohmann::json& j) {
  Metrics m;
  m.avg_decel_diff = j.value("avg_decel_diff", 0.0);
  m.max_inst_decel_diff = j.value("max_inst_decel_diff", 0.0);
  m.max_inst_decel_diff_after_buildup = j.value("max_inst_decel_diff_after_buildup", 0.0);
  m.avg_decel_diff_jerk_limited = j.value("avg_decel_diff_jerk_limited", 0.0);
  m.max_inst_decel_diff_jerk_limited = j.value("max_inst_decel_diff_jerk_limited", 0.0);
  m.stop_distance_error_m = j.value("stop_distance_error_m", 0.0);
  m.stop_distance_error_pct = j.value("stop_distance_error_pct", 0.0);
  m.valve_actions = j.value("valve_actions", 0u);
  m.stop_distance_m = j.value("stop_distance_m", 0.0);
  m.stop_time_s = j.value("stop_time_s", 0.0);
  m.slide_time_s = j.value("slide_time_s", 0.0);
  m.wsp_dumps = j.value("wsp_dumps", 0u);
  m.stopped = j.value("stopped", false);
  m.held_drift_m = j.value("held_drift_m", 0.0);
  m.rolled_back_m = j.value("rolled_back_m", 0.0);
  m.end_speed_mps = j.value("end_speed_mps", 0.0);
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
