#pragma once
// Typed, range-checked reads from a parsed TOML document, where every error
// names the file, the line and the key: "FILE:LINE: KEY: what is wrong".
// Shared by the gateway configuration and the plant's scenario files.
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "brake/control/curve.hpp"

namespace brake::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses TOML text; a syntax error becomes a ConfigError with its line.
toml::table parse_toml(std::string_view text, const std::string& file_name);
// A number as an error message shows it: 0.05, 1e+09.
std::string format_number(double v);
// The whole file as text; ConfigError "FILE: cannot open" when it cannot be read.
std::string read_file(const std::filesystem::path& file);

class Reader {
 public:
  Reader(const toml::table& root, std::string file) : root_(root), file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& what) const;
  // Like fail, at the key's line when the document has the key.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const { fail(find(key), key, what); }

  // `key` is a dotted path, with [n] for array elements: "train.cars[1].motor".
  const toml::node* find(const std::string& key) const { return root_.at_path(key).node(); }

  double number(const std::string& key, double fallback, double lo, double hi) const;
  long integer(const std::string& key, long fallback, long lo, long hi) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  // One of `choices`, returned as its index.
  std::size_t choice(const std::string& key, std::size_t fallback, std::initializer_list<std::string_view> choices) const;
  // [[x, y], ...] with x increasing from x_lo, y in [y_lo, y_hi]; empty when absent.
  std::vector<control::Curve::Point> pairs(const std::string& key, double x_lo, double y_lo, double y_hi) const;
  // Number of elements of an array (of tables); 0 when absent.
  std::size_t array_size(const std::string& key) const;

  // Every leaf key must be one of `known`; array elements are matched with "[]": "train.cars[].motor",
  // and "key.*" admits any table at `key` (its reader checks the keys).
  void only_known_keys(const std::vector<std::string>& known) const;

 private:
  void check_node(const toml::node& node, const std::string& key, const std::string& pattern,
                  const std::vector<std::string>& known) const;

  const toml::table& root_;
  std::string file_;
};

}  // namespace brake::config
