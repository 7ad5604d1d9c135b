#pragma once
// A test of the paper's bench as data: what the train really is, what its
// sensors report, the track, and the brake command. Parsed from TOML files
// (plant/scenarios/*.toml, schema in plant/scenarios/README.md).
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "brake/config/gateway_config.hpp"
#include "brake/config/toml_reader.hpp"
#include "brake/control/curve.hpp"
#include "brake/control/controller.hpp"
#include "brake/plant/deviations.hpp"

namespace brake::plant {

struct Scenario {
  std::string name;
  std::string paper_reference;  // e.g. "Fig. 10a / Table 3"
  std::string description;
  std::string file;  // where it was read from: errors found later name it

  // The train this scenario needs (train.config, a brake-gatewayd
  // configuration): null means whatever train the caller runs.
  std::filesystem::path train_config;
  std::shared_ptr<const config::GatewayConfig> train;

  // Actual train (the plant) and what its load sensors report, as a fraction
  // of the AW3 payload (AW0 = 0, AW1 = 0.33, AW2 = 0.67, AW3 = 1). Without a
  // reported load, each air spring reads its car's actual load.
  double load_fraction = 1.0;
  std::optional<double> reported_load_fraction;
  double initial_speed_mps = 140 / 3.6;
  bool ed_enabled = false;

  // Actual pad friction f = friction_at_zero + friction_per_kmh * v[km/h].
  double friction_at_zero = 0.35;
  double friction_per_kmh = 0;
  bool friction_preset = true;  // true: the EBCU's preset per car type (0.34 / 0.36)

  control::Curve gradient_per_mille;  // x: distance m
  control::Curve adhesion_mu{{0, 0.25}};  // the rail's, x: distance m (a wet patch)

  control::Demand demand = control::Demand::service;
  double service_level = 1.0;
  std::vector<control::Curve::Point> ato_steps;

  // Sensor errors.
  double pressure_gain = 1.0;
  double pressure_offset_pa = 0;
  double ed_feedback_gain = 1.0;
  unsigned seed = 1;

  // Where the real train differs from the EBCU's model, and how much a
  // fleet's trains scatter around that (deviations.hpp).
  Deviations actual;
  Deviations variation;

  double time_limit_s = 200;

  // After the stop: how long the run goes on (0: it ends at standstill), when
  // the TCMS releases the brake demand and when it asks for traction (both
  // after the stop, never when absent), and the tractive effort then (N, the
  // whole train, reached at 100 kN/s).
  double hold_s = 0;
  double release_after_stop_s = std::numeric_limits<double>::infinity();
  double traction_after_stop_s = std::numeric_limits<double>::infinity();
  double traction_n = 0;

  // The bus in lockstep: 0 is ideal (vcan: every frame arrives as it is
  // sent); else frames take their wire time at this bitrate, in arbitration
  // order. The gateway's period starts this long after the train's nodes send.
  double bus_bitrate_bps = 0;
  double gateway_phase_s = 0;
};

using ScenarioError = config::ConfigError;

// Throws ScenarioError "FILE:LINE: KEY: what is wrong". A train.config is
// read relative to the folder of `file_name`.
Scenario parse_scenario(std::string_view toml_text, const std::string& file_name);
// `load_train` reads a train.config (given the resolved path); campaigns pass one that reads each file once.
using TrainLoader = std::function<std::shared_ptr<const config::GatewayConfig>(const std::filesystem::path&)>;
Scenario parse_scenario(const toml::table& root, const std::string& file_name, const TrainLoader& load_train = {});
Scenario load_scenario(const std::filesystem::path& file);
// NAME (looked up in `dir` as NAME.toml) or a path to a file.
Scenario find_scenario(const std::string& name_or_file, const std::filesystem::path& dir);
// The file of find_scenario(name_or_file, dir); ScenarioError when there is none.
std::filesystem::path scenario_file(const std::string& name_or_file, const std::filesystem::path& dir);

// What the scenario's brake command asks of `train` at this time after
// initiation and this speed: Table 1's curve, fast, emergency or ATO's step.
double demanded_decel_mps2(const Scenario& scenario, const control::TrainConfig& train, double time_s,
                           double speed_mps) noexcept;

// The train a run of `scenario` simulates: its own, else `fallback`.
const config::GatewayConfig& train_of(const Scenario& scenario, const config::GatewayConfig& fallback);

}  // namespace brake::plant
