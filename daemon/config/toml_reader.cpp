#include "brake/config/toml_reader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace brake::config {
std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

toml::table parse_toml(std::string_view text, const std::string& file_name) {
  try {
    return toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(file_name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void Reader::fail(const toml::node* node, const std::string& key, const std::string& what) const {
  // A node without a source (copied, or made by a campaign) has no line to give.
  if (!node || node->source().begin.line == 0) throw ConfigError(file_ + ": " + key + ": " + what);
  throw ConfigError(file_ + ":" + std::to_string(node->source().begin.line) + ": " + key + ": " + what);
}

double Reader::number(const std::string& key, double fallback, double lo, double hi) const {
  const auto* node = find(key);
  if (!node) return fallback;
  const auto v = node->value<double>();
  if (!v) fail(node, key, "expected a number");
  if (!(*v >= lo && *v <= hi)) fail(node, key, "must be between " + format_number(lo) + " and " + format_number(hi));
  return *v;
}

long Reader::integer(const std::string& key, long fallback, long lo, long hi) const {
  const auto* node = find(key);
  if (!node) return fallback;
  const auto v = node->value_exact<std::int64_t>();
  if (!v) fail(node, key, "expected an integer");
  if (*v < lo || *v > hi) fail(node, key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<long>(*v);
}

std::string Reader::text(const std::string& key, const std::string& fallback) const {
  const auto* node = find(key);
  if (!node) return fallback;
  const auto v = node->value_exact<std::string>();
  if (!v) fail(node, key, "expected a string");
  return *v;
}

bool Reader::boolean(const std::string& key, bool fallback) const {
  const auto* node = find(key);
  if (!node) return fallback;
  const auto v = node->value_exact<bool>();
  if (!v) fail(node, key, "expected true or false");
  return *v;
}

std::size_t Reader::choice(const std::string& key, std::size_t fallback,
                           std::initializer_list<std::string_view> choices) const {
  const auto* node = find(key);
  if (!node) return fallback;
  const auto v = node->value_exact<std::string>();
  std::string expected;
  std::size_t i = 0;
  for (const auto c : choices) {
    if (v && *v == c) return i;
    expected += (i == 0 ? "" : (i + 1 == choices.size() ? " or " : ", ")) + std::string(c);
    ++i;
  }
  fail(node, key, "expected " + expected);
}

std::vector<control::Curve::Point> Reader::pairs(const std::string& key, double x_lo, double y_lo, double y_hi) const {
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
    if (!(y >= y_lo && y <= y_hi)) fail(&item, key, "value must be between " + format_number(y_lo) + " and " + format_number(y_hi));
    out.push_back({x, y});
  }
  if (out.size() > control::Curve::kMaxPoints)
    fail(node, key, "at most " + std::to_string(control::Curve::kMaxPoints) + " points");
  return out;
}

std::size_t Reader::array_size(const std::string& key) const {
  const auto* node = find(key);
  if (!node) return 0;
  const auto* array = node->as_array();
  if (!array) fail(node, key, "expected an array");
  return array->size();
}

void Reader::only_known_keys(const std::vector<std::string>& known) const {
  for (const auto& [k, node] : root_) check_node(node, std::string(k.str()), std::string(k.str()), known);
}

void Reader::check_node(const toml::node& node, const std::string& key, const std::string& pattern,
                        const std::vector<std::string>& known) const {
  const bool is_known = std::find(known.begin(), known.end(), pattern) != known.end();
  if (const auto* table = node.as_table()) {
    // "key.*": a table whose keys the reader of `key` checks itself.
    if (std::find(known.begin(), known.end(), pattern + ".*") != known.end()) return;
    for (const auto& [k, sub] : *table)
      check_node(sub, key + "." + std::string(k.str()), pattern + "." + std::string(k.str()), known);
    return;
  }
  if (const auto* array = node.as_array(); array && !is_known) {
    // An array of tables: its elements' keys are checked against "key[].sub".
    std::size_t i = 0;
    for (const auto& item : *array) {
      if (!item.is_table()) fail(&node, key, "unknown key");
      check_node(item, key + "[" + std::to_string(i++) + "]", pattern + "[]", known);
    }
    return;
  }
  if (!is_known) fail(&node, key, "unknown key");
}

}  // namespace brake::config
