#include "brake/plant/scenario.hpp"

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace brake::plant {
namespace {

class Reader {
 public:
  Reader(const toml::table& root, const std::string& file) : root_(root), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& what) const {
    const auto line = node ? node->source().begin.line : 0;
    throw ScenarioError(file_ + ":" + std::to_string(line) + ": " + key + ": " + what);
  }

  const toml::node* find(const std::string& key) const { return root_.at_path(key).node(); }

  double number(const std::string& key, double fallback, double lo, double hi) const {
    const auto* node = find(key);
    if (!node) return fallback;
    const auto v = node->value<double>();
    if (!v) fail(node, key, "expected a number");
    if (!(*v >= lo && *v <= hi)) fail(node, key, "must be between " + fmt(lo) + " and " + fmt(hi));
    return *v;
  }

  std::string text(const std::string& key, const std::string& fallback) const {
    const auto* node = find(key);
    if (!node) return fallback;
    const auto v = node->value<std::string>();
    if (!v) fail(node, key, "expected a string");
    return *v;
  }

  bool boolean(const std::string& key, bool fallback) const {
    const auto* node = find(key);
    if (!node) return fallback;
    const auto v = node->value<bool>();
    if (!v) fail(node, key, "expected true or false");
    return *v;
  }

  // "AW0".."AW3" or a number 0..1.2
  double load(const std::string& key, double fallback) const {
    const auto* node = find(key);
    if (!node) return fallback;
    if (auto s = node->value<std::string>()) {
      if (*s == "AW0") return 0.0;
      if (*s == "AW1") return 1.0 / 3;
      if (*s == "AW2") return 2.0 / 3;
      if (*s == "AW3") return 1.0;
      fail(node, key, "expected AW0, AW1, AW2, AW3 or a fraction of the AW3 payload");
    }
    return number(key, fallback, 0, 1.2);
  }

  std::vector<control::Curve::Point> pairs(const std::string& key, double x_lo, double y_lo, double y_hi) const {
    std::vector<control::Curve::Point> out;
    const auto* node = find(key);
    if (!node) return out;
    const auto* array = node->as_array();
    if (!array) fail(node, key, "expected an array of [x, y] pairs");
    for (const auto& item : *array) {
      const auto* pair = item.as_array();
      if (!pair || pair->size() != 2 || !(*pair)[0].value<double>() || !(*pair)[1].value<double>())
        fail(&item, key, "each entry must be [number, number]");
      const double x = *(*pair)[0].value<double>();
      const double y = *(*pair)[1].value<double>();
      if (x < x_lo || (!out.empty() && !(x > out.back().x))) fail(&item, key, "x values must increase");
      if (!(y >= y_lo && y <= y_hi)) fail(&item, key, "value must be between " + fmt(y_lo) + " and " + fmt(y_hi));
      out.push_back({x, y});
    }
    if (out.size() > control::Curve::kMaxPoints) fail(node, key, "at most 16 points");
    return out;
  }

  void only_known_keys(const std::vector<std::string>& known) const {
    check_table(root_, "", known);
  }

 private:
  void check_table(const toml::table& table, const std::string& prefix, const std::vector<std::string>& known) const {
    for (const auto& [k, node] : table) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const auto* sub = node.as_table()) {
        check_table(*sub, key, known);
        continue;
      }
      bool ok = false;
      for (const auto& name : known) ok = ok || name == key;
      if (!ok) fail(&node, key, "unknown key");
    }
  }

  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const toml::table& root_;
  std::string file_;
};

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& file_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, file_name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(file_name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  const Reader r(root, file_name);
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
  s.load_fraction = r.load("train.load", 1.0);
  s.reported_load_fraction = r.load("train.reported_load", s.load_fraction);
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
  const auto mode = r.text("command.mode", "service");
  if (mode == "service") s.demand = control::Demand::service;
  else if (mode == "fast") s.demand = control::Demand::fast;
  else if (mode == "emergency") s.demand = control::Demand::emergency;
  else if (mode == "ato") s.demand = control::Demand::ato;
  else r.fail(r.find("command.mode"), "command.mode", "expected service, fast, emergency or ato");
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
  std::ifstream in(file);
  if (!in) throw ScenarioError(file.string() + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), file.string());
}

Scenario find_scenario(const std::string& name_or_file, const std::filesystem::path& dir) {
  const std::filesystem::path direct(name_or_file);
  if (std::filesystem::exists(direct) && !std::filesystem::is_directory(direct)) return load_scenario(direct);
  return load_scenario(dir / (name_or_file + ".toml"));
}

}  // namespace brake::plant
