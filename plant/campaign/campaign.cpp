#include "brake/plant/campaign.hpp"

#include <algorithm>
#include <sstream>

#include "brake/config/toml_reader.hpp"
#include "brake/plant/gaussian_noise.hpp"
#include "brake/plant/true_train.hpp"

namespace brake::plant {
namespace {

// Sets `dotted` ("friction.constant") in `table` to a copy of `value`, making the tables on the way.
void set_path(toml::table& table, std::string_view dotted, const toml::node& value) {
  toml::table* t = &table;
  for (auto dot = dotted.find('.'); dot != std::string_view::npos; dot = dotted.find('.')) {
    const auto part = dotted.substr(0, dot);
    if (!(*t)[part].is_table()) t->insert_or_assign(part, toml::table{});
    t = (*t)[part].as_table();
    dotted.remove_prefix(dot + 1);
  }
  value.visit([&](const auto& v) { t->insert_or_assign(dotted, v); });
}

}  // namespace

// TOML as a person writes it: 0.3, not 0.29999999999999999; "AW0" in double quotes.
toml::format_flags readable_toml() noexcept {
  return (toml::toml_formatter::default_flags | toml::format_flags::relaxed_float_precision) &
         ~toml::format_flags::allow_literal_strings;
}

namespace {

std::string text_of(const toml::node& node) {
  std::ostringstream s;
  if (node.is_table()) s << toml::toml_formatter(node, readable_toml() | toml::format_flags::terse_key_value_pairs);
  else node.visit([&](const auto& v) { s << toml::toml_formatter(toml::array{v}, readable_toml()); });
  std::string text = s.str();
  return node.is_table() ? text : text.substr(2, text.size() - 4);  // "[ x ]" -> "x"
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) { return (h ^ v) * 0x100000001B3ull + 0x9E3779B97F4A7C15ull; }

}  // namespace

std::size_t Campaign::combinations() const noexcept {
  std::size_t n = 1;
  for (const auto& g : grid) n *= g.values.size();
  return n;
}

std::size_t Campaign::runs() const noexcept {
  return bases.size() * combinations() * draws * seeds.size() * modes.size();
}

CampaignRun Campaign::run(std::size_t index) const noexcept {
  CampaignRun r;
  r.index = index;
  r.mode = modes[index % modes.size()];
  index /= modes.size();
  r.seed = seeds[index % seeds.size()];
  index /= seeds.size();
  r.draw = index % draws;
  index /= draws;
  r.combination = index % combinations();
  r.base = index / combinations();
  return r;
}

std::size_t Campaign::grid_value(const CampaignRun& run, std::size_t g) const noexcept {
  std::size_t c = run.combination;
  for (std::size_t k = grid.size(); k-- > g + 1;) c /= grid[k].values.size();
  return c % grid[g].values.size();
}

double Campaign::random_value(const CampaignRun& run, std::size_t r) const noexcept {
  // Every run but the other modes of the same train draws values of its own.
  std::uint64_t h = mix(mix(mix(mix(mix(random_seed, run.base), run.combination), run.draw), run.seed), r);
  GaussianNoise draw(h);
  // Six significant digits, so that what the listing shows is the value that ran.
  return std::stod(config::format_number(random[r].lo + (random[r].hi - random[r].lo) * draw.uniform()));
}

toml::table Campaign::scenario_table(const CampaignRun& run) const {
  toml::table t = bases[run.base].table;
  for (std::size_t g = 0; g < grid.size(); ++g) set_path(t, grid[g].key, *grid[g].values[grid_value(run, g)]);
  for (std::size_t r = 0; r < random.size(); ++r) set_path(t, random[r].key, toml::value<double>(random_value(run, r)));
  set_path(t, "sensors.seed", toml::value<std::int64_t>(run.seed));
  return t;
}

TrainLoader Campaign::train_loader() const {
  return [trains = trains_](const std::filesystem::path& p) {
    const std::lock_guard lock(trains->mutex);
    auto& train = trains->loaded[p];
    if (!train) train = std::make_shared<const config::GatewayConfig>(config::load_gateway_config(p));
    return train;
  };
}

Scenario Campaign::scenario(const CampaignRun& run) const {
  return parse_scenario(scenario_table(run), bases[run.base].file.string(), train_loader());
}

std::string Campaign::grid_text(std::size_t g, std::size_t v) const { return text_of(*grid[g].values[v]); }

std::vector<std::pair<std::string, std::string>> Campaign::parameters(const CampaignRun& run) const {
  std::vector<std::pair<std::string, std::string>> p;
  for (std::size_t g = 0; g < grid.size(); ++g) p.emplace_back(grid[g].key, grid_text(g, grid_value(run, g)));
  for (std::size_t r = 0; r < random.size(); ++r) p.emplace_back(random[r].key, config::format_number(random_value(run, r)));
  return p;
}

Campaign parse_campaign(std::string_view toml_text, const std::string& file_name,
                        const std::filesystem::path& scenario_dir, const config::GatewayConfig& train) {
  const toml::table root = config::parse_toml(toml_text, file_name);
  const config::Reader r(root, file_name);
  // A scenario given where a campaign is asked for: say so, rather than name its first key as unknown.
  if (!root.contains("scenarios") && (root.contains("train") || root.contains("command")))
    r.fail(nullptr, "scenarios", "required: this file is a scenario, not a campaign (run it with --scenario)");
  r.only_known_keys({"name", "description", "scenarios", "modes", "seeds", "draws", "random_seed", "grid.*",
                     "random.*", "plot.x", "plot.y"});
  Campaign c;
  c.file = file_name;
  c.name = r.text("name", "");
  if (c.name.empty()) r.fail(nullptr, "name", "required");
  c.description = r.text("description", "");
  const auto folder = std::filesystem::path(file_name).parent_path();

  // Base scenarios: a file beside the campaign, else a name in the scenario folder.
  const auto* scenarios = r.find("scenarios");
  if (!scenarios || !scenarios->is_array() || scenarios->as_array()->empty())
    r.fail(scenarios, "scenarios", "required: a list of scenario names or files");
  for (const auto& item : *scenarios->as_array()) {
    const auto name = item.value<std::string>();
    if (!name) r.fail(&item, "scenarios", "expected a scenario name or file");
    std::filesystem::path path = folder / *name;
    if (!std::filesystem::is_regular_file(path)) {
      try {
        path = scenario_file(*name, scenario_dir);
      } catch (const ScenarioError& e) {
        r.fail(&item, "scenarios", e.what());
      }
    }
    const auto base = load_scenario(path);  // the base itself must be a valid scenario
    c.bases.push_back({base.name, path, config::parse_toml(config::read_file(path), path.string())});
  }

  if (const auto* modes = r.find("modes")) {
    if (!modes->is_array()) r.fail(modes, "modes", "expected a list of modes");
    for (const auto& item : *modes->as_array()) {
      const auto mode = control::mode_from_name(item.value<std::string>().value_or(""));
      if (!mode) r.fail(&item, "modes", "expected " + control::mode_list());
      c.modes.push_back(*mode);
    }
  } else {
    c.modes = {control::Mode::nominal, control::Mode::decel};
  }
  if (const auto* seeds = r.find("seeds"); seeds && seeds->is_array()) {
    for (const auto& item : *seeds->as_array()) {
      const auto seed = item.value_exact<std::int64_t>();
      if (!seed || *seed < 0 || *seed > 1'000'000'000) r.fail(&item, "seeds", "expected seeds from 0 to 1e9");
      c.seeds.push_back(static_cast<unsigned>(*seed));
    }
  } else {
    const long n = r.integer("seeds", 1, 0, 1'000'000);
    for (long s = 1; s <= n; ++s) c.seeds.push_back(static_cast<unsigned>(s));
  }
  c.random_seed = static_cast<std::uint64_t>(r.integer("random_seed", 1, 0, 1'000'000'000));

  if (const auto* grid = r.find("grid")) {
    if (!grid->is_table()) r.fail(grid, "grid", "expected a table of KEY = [values]");
    for (const auto& [k, node] : *grid->as_table()) {
      const std::string key(k.str());
      const auto* values = node.as_array();
      if (!values) r.fail(&node, "grid." + key, "expected a list of values");
      Campaign::GridParameter p{key, {}, static_cast<int>(node.source().begin.line)};
      for (const auto& v : *values) {
        // A train given in the campaign is relative to the campaign, as every path in it.
        if (key == "train.config" && v.is_string())
          p.values.push_back(std::make_unique<toml::value<std::string>>((folder / *v.value<std::string>()).string()));
        else
          v.visit([&](const auto& x) { p.values.push_back(std::make_unique<std::decay_t<decltype(x)>>(x)); });
      }
      c.grid.push_back(std::move(p));
    }
  }
  if (const auto* random = r.find("random")) {
    if (!random->is_table()) r.fail(random, "random", "expected a table of KEY = [lo, hi]");
    for (const auto& [k, node] : *random->as_table()) {
      const std::string key = std::string(k.str());
      const auto* range = node.as_array();
      if (!range || range->size() != 2 || !(*range)[0].value<double>() || !(*range)[1].value<double>() ||
          !(*(*range)[0].value<double>() < *(*range)[1].value<double>()))
        r.fail(&node, "random." + key, "expected [lo, hi] with lo < hi");
      for (const auto& g : c.grid)
        if (g.key == key) r.fail(&node, "random." + key, "already varied in [grid]");
      c.random.push_back({key, *(*range)[0].value<double>(), *(*range)[1].value<double>(),
                          static_cast<int>(node.source().begin.line)});
    }
  }
  // A TOML table has no order of its own: keep the file's, as people read it (one key a line).
  // (std::sort: libstdc++ 12's stable_sort buffer trips AddressSanitizer under clang.)
  std::sort(c.grid.begin(), c.grid.end(), [](const auto& a, const auto& b) { return a.line < b.line; });
  std::sort(c.random.begin(), c.random.end(), [](const auto& a, const auto& b) { return a.line < b.line; });
  if (r.find("draws") && c.random.empty()) r.fail("draws", "draws of what: there is no [random] parameter");
  c.draws = static_cast<std::size_t>(r.integer("draws", 1, 0, 1'000'000));

  for (const char* axis : {"plot.x", "plot.y"}) {
    const auto key = r.text(axis, "");
    if (key.empty()) continue;
    bool in_grid = false;
    for (const auto& g : c.grid) in_grid = in_grid || g.key == key;
    if (!in_grid) r.fail(axis, key + " is not a [grid] parameter");
    (std::string_view(axis) == "plot.x" ? c.plot_x : c.plot_y) = key;
  }
  if (c.plot_x.empty() != c.plot_y.empty()) r.fail(c.plot_x.empty() ? "plot.y" : "plot.x", "give both plot.x and plot.y");

  if (c.runs() == 0) {
    std::string why = c.seeds.empty() ? "seeds" : c.modes.empty() ? "modes" : c.draws == 0 ? "draws" : "";
    for (const auto& g : c.grid)
      if (g.values.empty()) why = "grid." + g.key;
    r.fail(why, "the campaign has no runs (an empty list)");
  }

  // Every value on every base scenario, then every combination with the
  // random parameters at both ends of their ranges, must make a scenario and
  // a train that the scenario's lists fit: nothing runs otherwise.
  auto problem = [&](const toml::table& table, std::size_t b) -> std::string {
    try {
      const auto s = parse_scenario(table, c.bases[b].file.string(), c.train_loader());
      make_true_train(train_of(s, train).control.train, s);
      return "";
    } catch (const ScenarioError& e) {
      return "on " + c.bases[b].name + ": " + e.what();
    }
  };
  auto at_end = [](const Campaign::RandomParameter& p, double end) { return toml::value<double>(p.lo + end * (p.hi - p.lo)); };
  for (std::size_t b = 0; b < c.bases.size(); ++b) {
    for (const auto& g : c.grid)
      for (const auto& v : g.values) {
        auto table = c.bases[b].table;
        set_path(table, g.key, *v);
        if (const auto e = problem(table, b); !e.empty())
          throw CampaignError(file_name + ":" + std::to_string(g.line) + ": grid." + g.key + " = " + text_of(*v) + ": " + e);
      }
    for (const auto& p : c.random)
      for (double end : {0.0, 1.0}) {
        auto table = c.bases[b].table;
        set_path(table, p.key, at_end(p, end));
        if (const auto e = problem(table, b); !e.empty())
          throw CampaignError(file_name + ":" + std::to_string(p.line) + ": random." + p.key + ": " + e);
      }
    for (std::size_t combination = 0; combination < c.combinations(); ++combination)
      for (double end : {0.0, 1.0}) {
        const CampaignRun run{0, b, combination, 0, c.seeds.front(), c.modes.front()};
        auto table = c.scenario_table(run);
        for (const auto& p : c.random) set_path(table, p.key, at_end(p, end));
        if (const auto e = problem(table, b); !e.empty()) {
          std::string what;
          const auto parameters = c.parameters(run);
          for (std::size_t g = 0; g < c.grid.size(); ++g)
            what += (what.empty() ? "" : ", ") + parameters[g].first + " = " + parameters[g].second;
          throw CampaignError(file_name + ": grid: " + what + ": " + e);
        }
        if (c.random.empty()) break;
      }
  }
  return c;
}

Campaign load_campaign(const std::filesystem::path& file, const std::filesystem::path& scenario_dir,
                       const config::GatewayConfig& train) {
  return parse_campaign(config::read_file(file), file.string(), scenario_dir, train);
}

}  // namespace brake::plant
