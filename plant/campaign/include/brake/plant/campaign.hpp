#pragma once
// A campaign: base scenarios, parameters varied over a grid or drawn from
// ranges (any key of the scenario schema, [actual] included), seeds and modes,
// expanded into runs. Run i is a pure function of the file and i, so runs can
// go to any thread in any order. Schema in plant/campaigns/README.md.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "brake/control/train_config.hpp"
#include "brake/plant/scenario.hpp"

namespace brake::plant {

using CampaignError = config::ConfigError;

struct CampaignRun {
  std::size_t index = 0;
  std::size_t base = 0;   // which base scenario
  std::size_t combination = 0;  // of the grid
  std::size_t draw = 0;   // of the random parameters
  unsigned seed = 1;
  control::Mode mode = control::Mode::decel;
};

class Campaign {
 public:
  struct Base {
    std::string name;
    std::filesystem::path file;
    toml::table table;
  };
  struct GridParameter {
    std::string key;  // a dotted scenario key: "friction.constant", "actual.friction_factor"
    std::vector<std::unique_ptr<toml::node>> values;
    int line = 0;
  };
  struct RandomParameter {
    std::string key;
    double lo = 0, hi = 0;
    int line = 0;
  };

  std::string name, description;
  std::filesystem::path file;
  std::vector<Base> bases;
  std::vector<GridParameter> grid;
  std::vector<RandomParameter> random;
  std::size_t draws = 1;          // random draws per grid point
  std::uint64_t random_seed = 1;
  std::vector<unsigned> seeds;
  std::vector<control::Mode> modes;
  std::string plot_x, plot_y;     // grid keys of the heat map; empty: none asked for

  std::size_t combinations() const noexcept;
  std::size_t runs() const noexcept;
  CampaignRun run(std::size_t index) const noexcept;
  // The run's scenario document: the base with the run's parameters and seed set.
  toml::table scenario_table(const CampaignRun& run) const;
  Scenario scenario(const CampaignRun& run) const;
  // "key = value" of every varied parameter of the run, grid first, in the file's order.
  std::vector<std::pair<std::string, std::string>> parameters(const CampaignRun& run) const;
  // grid[g].values[v] as TOML writes it: 0.3, "AW2", [1.0, 0.9].
  std::string grid_text(std::size_t g, std::size_t v) const;
  // The index into grid[g].values of the run's value.
  std::size_t grid_value(const CampaignRun& run, std::size_t g) const noexcept;
  double random_value(const CampaignRun& run, std::size_t r) const noexcept;

 private:
  friend Campaign parse_campaign(std::string_view, const std::string&, const std::filesystem::path&,
                                 const config::GatewayConfig&);
  TrainLoader train_loader() const;
  // train.config files read once for all runs: a campaign's runs share a handful of trains.
  struct Trains {
    std::mutex mutex;
    std::map<std::filesystem::path, std::shared_ptr<const config::GatewayConfig>> loaded;
  };
  std::shared_ptr<Trains> trains_ = std::make_shared<Trains>();
};

// Base scenarios are names in `scenario_dir` or files relative to the
// campaign's folder; `train` is what runs whose scenario names no train run
// on. Every value is tried on every base scenario before anything runs:
// CampaignError "FILE:LINE: KEY: what is wrong", also when the campaign would
// expand to no run at all.
Campaign parse_campaign(std::string_view toml_text, const std::string& file_name,
                        const std::filesystem::path& scenario_dir, const config::GatewayConfig& train);
Campaign load_campaign(const std::filesystem::path& file, const std::filesystem::path& scenario_dir,
                       const config::GatewayConfig& train);

// How campaigns write TOML (values, worst-case scenarios): floats as short as they read back, strings in "".
toml::format_flags readable_toml() noexcept;

}  // namespace brake::plant
