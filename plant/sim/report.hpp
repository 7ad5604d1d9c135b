#pragma once
// What brake-sim and brake-plant print and write, in one form: the metrics as
// JSON (keys scenario, mode, avg_decel_diff, ...), the trace as CSV, plots.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "brake/plant/lockstep.hpp"
#include "svg_plot.hpp"

namespace brake::plant {

// Where scenario names are looked up: $BRAKE_SCENARIO_DIR, else the source
// tree this was built from, else PREFIX/share/brake-gateway/scenarios of the install.
std::string default_scenario_dir();
// The same for campaigns: $BRAKE_CAMPAIGN_DIR, plant/campaigns, share/brake-gateway/campaigns.
std::string default_campaign_dir();

// The train given with --config FILE (brake-gatewayd's configuration); the
// paper's test train when `file` is empty. Throws ScenarioError naming the file, line and key.
config::GatewayConfig load_train(const std::string& file);
// A scenario that names its own train may not be run against another --config:
// ScenarioError when `config_file` is given and is not the scenario's train.config.
void check_train(const Scenario& scenario, const std::string& config_file);

nlohmann::json metrics_json(const std::string& scenario, const std::string& mode, const Metrics& m);
// The metrics, and the gateway's faults the run raised by name ("faults": ["decel_excess"]) with the bogies it failed.
nlohmann::json run_json(const std::string& scenario, const std::string& mode, const RunResult& run);
std::string metrics_line(const std::string& scenario, const std::string& mode, const Metrics& m);
// The inverse of metrics_json, for tables of other runs.
Metrics metrics_from_json(const nlohmann::json& j);
void write_csv(const std::string& file, const std::vector<TracePoint>& trace);
// A trace written by write_csv; throws ScenarioError naming the file and line.
std::vector<TracePoint> read_csv(const std::string& file);
void write_plot(const std::string& file, const std::string& title, const std::vector<PlotSeries>& series);

}  // namespace brake::plant
