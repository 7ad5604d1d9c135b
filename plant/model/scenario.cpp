#include "brake/plant/scenario.hpp"

#include "brake/config/toml_reader.hpp"

namespace brake::plant {
namespace {

// "AW0".."AW3" or a fraction 0..1.2 of the AW3 payload.
double load_fraction(const config::Reader& r, const std::string& key, double fallback) {
  const auto* node = r.find(key);
  if (node && node->is_string()) return static_cast<double>(r.choice(key, 0, {"AW0", "AW1", "AW2", "AW3"})) / 3;
  return r.number(key, fallback, 0, 1.2);
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& file_name) {
  const toml::table root = config::parse_toml(toml_text, file_name);
  const config::Reader r(root, file_name);
  r.only_known_keys({"name", "paper", "description", "time_limit_s", "train.load", "train.reported_load",
                     "train.initial_speed_kmh", "train.ed_enabled", "friction.constant", "friction.at_zero",
                     "friction.per_kmh", "track.gradient_per_mille", "adhesion.mu", "command.mode", "command.level",
                     "command.ato", "sensors.pressure_gain", "sensors.pressure_offset_kpa",
                     "sensors.ed_feedback_gain", "sensors.seed"});
  Scenario s;
  s.name = r.text("name", "");
  if (s.name.empty()) r.fail(nullptr, "name", "required");
  s.paper_reference = r.text("paper", "");
  s.description = r.text("description", "");
  s.time_limit_s = r.number("time_limit_s", 200, 1, 3600);
  s.load_fraction = load_fraction(r, "train.load", 1.0);
  s.reported_load_fraction = load_fraction(r, "train.reported_load", s.load_fraction);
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
  const auto gradient = r.pairs("track.gradient_per_mille", 0, -60, 60);
  if (!s.gradient_per_mille.assign(gradient)) r.fail(r.find("track.gradient_per_mille"), "track.gradient_per_mille", "invalid");
  s.adhesion = r.number("adhesion.mu", 0.25, 0.01, 0.6);
  constexpr control::Demand kModes[] = {control::Demand::service, control::Demand::fast, control::Demand::emergency,
                                        control::Demand::ato};
  s.demand = kModes[r.choice("command.mode", 0, {"service", "fast", "emergency", "ato"})];
  s.service_level = r.number("command.level", 100, 0, 100) / 100.0;
  s.ato_steps = r.pairs("command.ato", 0, 0, 1.2);
  if (s.demand == control::Demand::ato && s.ato_steps.empty())
    r.fail(r.find("command.mode"), "command.ato", "ato mode needs [[time_s, decel], ...] steps");
  s.pressure_gain = r.number("sensors.pressure_gain", 1.0, 0.5, 1.5);
  s.pressure_offset_pa = r.number("sensors.pressure_offset_kpa", 0, -100, 100) * 1e3;
  s.ed_feedback_gain = r.number("sensors.ed_feedback_gain", 1.0, 0.5, 1.5);
  s.seed = static_cast<unsigned>(r.number("sensors.seed", 1, 0, 1e9));
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(config::read_file(file), file.string());
}

Scenario find_scenario(const std::string& name_or_file, const std::filesystem::path& dir) {
  const std::filesystem::path direct(name_or_file);
  if (std::filesystem::exists(direct) && !std::filesystem::is_directory(direct)) return load_scenario(direct);
  return load_scenario(dir / (name_or_file + ".toml"));
}

}  // namespace brake::plant
