#pragma once
// A test of the paper's bench as data: what the train really is, what its
// sensors report, the track, and the brake command. Parsed from TOML files
// (plant/scenarios/*.toml, schema in plant/scenarios/README.md).
#include <filesystem>
#include <string>
#include <vector>

#include "brake/config/toml_reader.hpp"
#include "brake/control/curve.hpp"
#include "brake/control/controller.hpp"

namespace brake::plant {

struct Scenario {
  std::string name;
  std::string paper_reference;  // e.g. "Fig. 10a / Table 3"
  std::string description;

  // Actual train (the plant) and what its load sensors report, as a fraction
  // of the AW3 payload (AW0 = 0, AW1 = 0.33, AW2 = 0.67, AW3 = 1).
  double load_fraction = 1.0;
  double reported_load_fraction = 1.0;
  double initial_speed_mps = 140 / 3.6;
  bool ed_enabled = false;

  // Actual pad friction f = friction_at_zero + friction_per_kmh * v[km/h].
  double friction_at_zero = 0.35;
  double friction_per_kmh = 0;
  bool friction_preset = true;  // true: the EBCU's preset per car type (0.34 / 0.36)

  control::Curve gradient_per_mille;  // x: distance m

  double adhesion = 0.25;

  control::Demand demand = control::Demand::service;
  double service_level = 1.0;
  std::vector<control::Curve::Point> ato_steps;

  // Sensor errors.
  double pressure_gain = 1.0;
  double pressure_offset_pa = 0;
  double ed_feedback_gain = 1.0;
  unsigned seed = 1;

  double time_limit_s = 200;
};

using ScenarioError = config::ConfigError;

// Throws ScenarioError "FILE:LINE: KEY: what is wrong".
Scenario parse_scenario(std::string_view toml_text, const std::string& file_name);
Scenario load_scenario(const std::filesystem::path& file);
// NAME (looked up in `dir` as NAME.toml) or a path to a file.
Scenario find_scenario(const std::string& name_or_file, const std::filesystem::path& dir);

}  // namespace brake::plant
