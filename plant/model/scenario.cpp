#include "brake/plant/scenario.hpp"

#include <cmath>
#include <cstdlib>

#include "brake/config/toml_reader.hpp"

namespace brake::plant {
namespace {

// "AW0".."AW3" or a fraction 0..1.2 of the AW3 payload.
double load_fraction(const config::Reader& r, const std::string& key, double fallback) {
  const auto* node = r.find(key);
  if (node && node->is_string()) return static_cast<double>(r.choice(key, 0, {"AW0", "AW1", "AW2", "AW3"})) / 3;
  return r.number(key, fallback, 0, 1.2);
}

// A profile along the line [[distance_m, value], ...], linear between its
// points, or one number for the whole line.
control::Curve along_the_line(const config::Reader& r, const std::string& key, double fallback, double lo, double hi) {
  const auto* node = r.find(key);
  std::vector<control::Curve::Point> points{{0, fallback}};
  if (node && !node->is_array()) points = {{0, r.number(key, fallback, lo, hi)}};
  else if (node) points = r.pairs(key, 0, lo, hi);
  control::Curve curve;
  if (!curve.assign(points)) r.fail(node, key, "invalid");
  return curve;
}

// A number for every element, [a, b, ...] in order from the cab, or
// { n = value, ... } for some elements by their 1-based number.
PerElement per_element(const config::Reader& r, const std::string& key, double lo, double hi) {
  PerElement p;
  const auto* node = r.find(key);
  if (!node) return p;
  p.line = static_cast<int>(node->source().begin.line);
  auto value = [&](const toml::node& n) {
    const auto v = n.value<double>();
    if (!v) r.fail(&n, key, "expected a number, a list of numbers or { n = number, ... }");
    if (!(*v >= lo && *v <= hi)) r.fail(&n, key, "must be between " + config::format_number(lo) + " and " +
                                                     config::format_number(hi));
    return *v;
  };
  if (const auto* array = node->as_array()) {
    if (array->empty()) r.fail(node, key, "an empty list");
    for (const auto& item : *array) p.values.push_back(value(item));
  } else if (const auto* table = node->as_table()) {
    p.sparse = true;
    for (const auto& [k, item] : *table) {
      const std::string n(k.str());
      char* end = nullptr;
      const long index = std::strtol(n.c_str(), &end, 10);
      if (n.empty() || *end != '\0' || index < 1 || index > 64)
        r.fail(&item, key + "." + n, "expected an element number from 1 (the cab end)");
      if (p.values.size() < static_cast<std::size_t>(index)) p.values.resize(index, std::nan(""));
      p.values[index - 1] = value(item);
    }
    if (p.values.empty()) r.fail(node, key, "names no element");
  } else {
    p.values.push_back(value(*node));
  }
  return p;
}

std::vector<std::string> known_keys() {
  std::vector<std::string> k = {"name", "paper", "description", "time_limit_s", "train.config", "train.load",
                                "train.reported_load", "train.initial_speed_kmh", "train.ed_enabled",
                                "friction.constant", "friction.at_zero", "friction.per_kmh",
                                "track.gradient_per_mille", "adhesion.mu", "command.mode", "command.level",
                                "command.ato", "command.hold_s", "command.release_after_stop_s",
                                "command.traction_after_stop_s", "command.traction_kn", "sensors.pressure_gain", "sensors.pressure_offset_kpa",
                                "sensors.ed_feedback_gain", "sensors.seed", "bus.bitrate_kbps",
                                "bus.gateway_phase_ms"};
  for (const auto& d : kDeviationKeys) {
    k.push_back("actual." + std::string(d.name));
    k.push_back("actual." + std::string(d.name) + ".*");
    if (d.scatter != Scatter::none) k.push_back("variation." + std::string(d.name));
  }
  return k;
}

}  // namespace

Scenario parse_scenario(const toml::table& root, const std::string& file_name, const TrainLoader& load_train) {
  const config::Reader r(root, file_name);
  static const std::vector<std::string> keys = known_keys();
  r.only_known_keys(keys);
  Scenario s;
  s.file = file_name;
  s.name = r.text("name", "");
  if (s.name.empty()) r.fail(nullptr, "name", "required");
  s.paper_reference = r.text("paper", "");
  s.description = r.text("description", "");
  s.time_limit_s = r.number("time_limit_s", 200, 1, 3600);
  if (const auto train = r.text("train.config", ""); !train.empty()) {
    s.train_config = std::filesystem::path(file_name).parent_path() / train;
    try {
      s.train = load_train ? load_train(s.train_config)
                           : std::make_shared<const config::GatewayConfig>(config::load_gateway_config(s.train_config));
    } catch (const config::ConfigError& e) {
      r.fail("train.config", e.what());
    }
  }
  s.load_fraction = load_fraction(r, "train.load", 1.0);
  if (r.find("train.reported_load")) s.reported_load_fraction = load_fraction(r, "train.reported_load", 1.0);
  s.initial_speed_mps = r.number("train.initial_speed_kmh", 140, 1, 160) / 3.6;
  s.ed_enabled = r.boolean("train.ed_enabled", false);
  if (const auto* c = r.find("friction.constant")) {
    if (r.find("friction.at_zero")) r.fail(c, "friction.constant", "give either constant or at_zero/per_kmh");
    s.friction_preset = false;
    s.friction_at_zero = r.number("friction.constant", 0.35, 0.05, 1.0);
  } else if (r.find("friction.at_zero")) {
    s.friction_preset = false;
    s.friction_at_zero = r.number("friction.at_zero", 0.35, 0.05, 1.0);
    s.friction_per_kmh = r.number("friction.per_kmh", 0, -0.005, 0.005);
  }
  s.gradient_per_mille = along_the_line(r, "track.gradient_per_mille", 0, -60, 60);
  s.adhesion_mu = along_the_line(r, "adhesion.mu", 0.25, 0.01, 0.6);
  constexpr control::Demand kModes[] = {control::Demand::service, control::Demand::fast, control::Demand::emergency,
                                        control::Demand::ato};
  s.demand = kModes[r.choice("command.mode", 0, {"service", "fast", "emergency", "ato"})];
  s.service_level = r.number("command.level", 100, 0, 100) / 100.0;
  s.ato_steps = r.pairs("command.ato", 0, 0, 1.2);
  if (s.demand == control::Demand::ato && s.ato_steps.empty())
    r.fail(r.find("command.mode"), "command.ato", "ato mode needs [[time_s, decel], ...] steps");
  s.hold_s = r.number("command.hold_s", 0, 0, 600);
  s.release_after_stop_s = r.number("command.release_after_stop_s", s.release_after_stop_s, 0, 600);
  s.traction_after_stop_s = r.number("command.traction_after_stop_s", s.traction_after_stop_s, 0, 600);
  s.traction_n = 1e3 * r.number("command.traction_kn", 0, 0, 2000);
  if (s.hold_s > 0 && s.time_limit_s < 200 + s.hold_s && !r.find("time_limit_s")) s.time_limit_s = 200 + s.hold_s;
  s.pressure_gain = r.number("sensors.pressure_gain", 1.0, 0.5, 1.5);
  s.pressure_offset_pa = r.number("sensors.pressure_offset_kpa", 0, -100, 100) * 1e3;
  s.ed_feedback_gain = r.number("sensors.ed_feedback_gain", 1.0, 0.5, 1.5);
  s.seed = static_cast<unsigned>(r.number("sensors.seed", 1, 0, 1e9));
  s.bus_bitrate_bps = 1e3 * r.number("bus.bitrate_kbps", 0, 0, 8000);
  if (s.bus_bitrate_bps > 0 && s.bus_bitrate_bps < 10e3) r.fail("bus.bitrate_kbps", "0 (ideal) or 10 to 8000 kbit/s");
  s.gateway_phase_s = 1e-3 * static_cast<double>(r.integer("bus.gateway_phase_ms", 0, 0, 99));
  for (std::size_t i = 0; i < kDeviations; ++i) {
    const auto& d = kDeviationKeys[i];
    s.actual[i] = per_element(r, "actual." + std::string(d.name), d.lo, d.hi);
    const std::string key = "variation." + std::string(d.name);
    if (const auto* node = r.find(key))
      s.variation[i] = {{r.number(key, 0, 0, d.scatter_hi)}, false, static_cast<int>(node->source().begin.line)};
  }
  return s;
}

Scenario parse_scenario(std::string_view toml_text, const std::string& file_name) {
  return parse_scenario(config::parse_toml(toml_text, file_name), file_name);
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(config::read_file(file), file.string());
}

std::filesystem::path scenario_file(const std::string& name_or_file, const std::filesystem::path& dir) {
  const std::filesystem::path direct(name_or_file);
  if (std::filesystem::exists(direct) && !std::filesystem::is_directory(direct)) return direct;
  const auto named = dir / (name_or_file + ".toml");
  if (!std::filesystem::exists(named)) throw ScenarioError(name_or_file + ": no such scenario (nor " + named.string() + ")");
  return named;
}

Scenario find_scenario(const std::string& name_or_file, const std::filesystem::path& dir) {
  return load_scenario(scenario_file(name_or_file, dir));
}

double demanded_decel_mps2(const Scenario& s, const control::TrainConfig& train, double time_s,
                           double speed_mps) noexcept {
  switch (s.demand) {
    case control::Demand::release: return 0;
    case control::Demand::service: return s.service_level * train.full_service_decel(speed_mps);
    case control::Demand::fast: return train.fast_decel_mps2;
    case control::Demand::emergency: return train.emergency_decel_mps2;
    case control::Demand::ato: {
      double a = 0;
      for (const auto& step : s.ato_steps)
        if (time_s >= step.x) a = step.y;
      return a;
    }
  }
  return 0;
}

const config::GatewayConfig& train_of(const Scenario& scenario, const config::GatewayConfig& fallback) {
  return scenario.train ? *scenario.train : fallback;
}

}  // namespace brake::plant
