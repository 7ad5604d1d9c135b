// Campaign files: parsing and its errors, the expansion into runs, and the
// summary's percentiles and heat map.
#include <gtest/gtest.h>

#include <set>

#include "brake/plant/campaign.hpp"
#include "brake/plant/campaign_summary.hpp"

namespace bpl = brake::plant;

namespace {

const std::string kScenarios = BRAKE_SOURCE_DIR "/plant/scenarios";
const std::string kFile = BRAKE_SOURCE_DIR "/plant/campaigns/test.toml";  // relative files resolve beside it

bpl::Campaign campaign(const std::string& text) {
  return bpl::parse_campaign(text, kFile, kScenarios, brake::config::GatewayConfig{});
}

std::string error_of(const std::string& text) {
  try {
    campaign(text);
  } catch (const bpl::CampaignError& e) {
    std::string what = e.what();
    const auto at = what.find("test.toml");
    return at == std::string::npos ? what : what.substr(at);
  }
  return "no error";
}

const std::string kGrid = R"(name = "g"
scenarios = ["friction-0.5", "service-blended.toml"]
modes = ["nominal", "decel"]
seeds = [3, 4]
[grid]
"friction.constant" = [0.3, 0.4, 0.5]
"train.load" = ["AW0", "AW3"]
[random]
"track.gradient_per_mille" = [-10, 10]
)";

}  // namespace

TEST(Campaign, ExpandsEveryBaseCombinationDrawSeedAndModeOnce) {
  const auto c = campaign(kGrid);
  EXPECT_EQ(c.bases.size(), 2u);
  EXPECT_EQ(c.combinations(), 6u);
  EXPECT_EQ(c.runs(), 2u * 6 * 1 * 2 * 2);
  std::set<std::tuple<std::size_t, std::size_t, unsigned, int>> seen;
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto r = c.run(i);
    EXPECT_EQ(r.index, i);
    seen.insert({r.base, r.combination, r.seed, static_cast<int>(r.mode)});
  }
  EXPECT_EQ(seen.size(), c.runs());
  // The modes of one train are neighbours, and share its scenario.
  EXPECT_EQ(c.run(0).mode, brake::control::Mode::nominal);
  EXPECT_EQ(c.run(1).mode, brake::control::Mode::decel);
  EXPECT_EQ(c.parameters(c.run(0)), c.parameters(c.run(1)));
}

TEST(Campaign, ARunsScenarioIsItsBaseWithItsValuesAndSeed) {
  const auto c = campaign(kGrid);
  for (std::size_t i = 0; i < c.runs(); ++i) {
    const auto run = c.run(i);
    const auto s = c.scenario(run);
    EXPECT_EQ(s.name, run.base == 0 ? "friction-0.5" : "service-blended");
    EXPECT_EQ(s.seed, run.seed);
    const double frictions[] = {0.3, 0.4, 0.5};
    EXPECT_DOUBLE_EQ(s.friction_at_zero, frictions[c.grid_value(run, 0)]);
    EXPECT_DOUBLE_EQ(s.load_fraction, c.grid_value(run, 1) == 0 ? 0.0 : 1.0);
    const double g = s.gradient_per_mille(100);
    EXPECT_GE(g, -10);
    EXPECT_LE(g, 10);
    EXPECT_DOUBLE_EQ(g, c.random_value(run, 0));
    EXPECT_EQ(c.parameters(run).size(), 3u);
  }
  // Each train draws its own line: another seed, another gradient; the same run, the same one.
  EXPECT_NE(c.random_value(c.run(0), 0), c.random_value(c.run(2), 0));
  EXPECT_EQ(campaign(kGrid).random_value(c.run(5), 0), c.random_value(c.run(5), 0));
}

TEST(Campaign, ErrorsNameFileLineAndKeyAndNothingRuns) {
  EXPECT_EQ(error_of("scenarios = [\"friction-0.5\"]\n"), "test.toml: name: required");
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\nruns = 3\n"), "test.toml:3: runs: unknown key");
  EXPECT_EQ(error_of("name = \"x\"\n"), "test.toml: scenarios: required: a list of scenario names or files");
  EXPECT_EQ(error_of("name = \"x\"\n[train]\nload = \"AW3\"\n[command]\nmode = \"service\"\nlevel = 100\n"),
            "test.toml: scenarios: required: this file is a scenario, not a campaign (run it with --scenario)");
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"no-such-scenario\"]\n")
                .find("test.toml:2: scenarios: no-such-scenario: no such scenario"),
            std::string::npos);
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\nmodes = [\"fast\"]\n"),
            "test.toml:3: modes: expected nominal, decel, pi or adaptive");
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\nseeds = \"many\"\n"),
            "test.toml:3: seeds: expected an integer");
  // A value out of the scenario schema's range, of the wrong type, or a key the schema does not have.
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"friction.constant\" = [0.3, 2.0]\n"),
            "test.toml:4: grid.friction.constant = 2.0: on friction-0.5: " BRAKE_SOURCE_DIR
            "/plant/scenarios/friction-0.5.toml: friction.constant: must be between 0.05 and 1");
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"train.load\" = [\"AW9\"]\n")
                .find("test.toml:4: grid.train.load = \"AW9\": on friction-0.5: "),
            std::string::npos);
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"actual.wheel_radius\" = [1]\n")
                .find("actual.wheel_radius: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"actual.friction_factor\" = [[1, 1, 1]]\n")
                .find("actual.friction_factor: 3 values for a train of 4 bogies"),
            std::string::npos);
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[random]\n\"friction.constant\" = [0.5, 0.3]\n"),
            "test.toml:4: random.friction.constant: expected [lo, hi] with lo < hi");
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[random]\n\"friction.constant\" = [0.3, 1.5]\n")
                .find("test.toml:4: random.friction.constant: on friction-0.5: "),
            std::string::npos);
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\ndraws = 4\n"),
            "test.toml:3: draws: draws of what: there is no [random] parameter");
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"friction.constant\" = [0.3]\n"
                     "[plot]\nx = \"friction.constant\"\ny = \"train.load\"\n"),
            "test.toml:7: plot.y: train.load is not a [grid] parameter");
  // Values that only clash together.
  EXPECT_NE(error_of("name = \"x\"\nscenarios = [\"friction-speed\"]\n[grid]\n\"friction.constant\" = [0.3]\n")
                .find("give either constant or at_zero/per_kmh"),
            std::string::npos);
}

TEST(Campaign, OfZeroRunsIsAnErrorNamingWhatIsEmpty) {
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\nseeds = 0\n"),
            "test.toml:3: seeds: the campaign has no runs (an empty list)");
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\nmodes = []\n"),
            "test.toml:3: modes: the campaign has no runs (an empty list)");
  EXPECT_EQ(error_of("name = \"x\"\nscenarios = [\"friction-0.5\"]\n[grid]\n\"friction.constant\" = []\n"),
            "test.toml: grid.friction.constant: the campaign has no runs (an empty list)");
}

TEST(Campaign, TheShippedCampaignsParse) {
  for (const auto& [name, runs] : {std::pair{"paper-envelope", 12960u}, std::pair{"fleet", 3000u},
                                   std::pair{"fleet-healthy", 3000u}, std::pair{"poor-rail", 405u},
                                   std::pair{"cylinder-model", 720u}, std::pair{"service-levels", 600u}}) {
    const auto c = bpl::load_campaign(BRAKE_SOURCE_DIR "/plant/campaigns/" + std::string(name) + ".toml", kScenarios,
                                      brake::config::GatewayConfig{});
    EXPECT_EQ(c.runs(), runs) << name;
  }
}

TEST(CampaignSummary, NearestRankPercentilesOfTheMagnitudeAndTheWorstWithItsSign) {
  const auto c = campaign("name = \"x\"\nscenarios = [\"friction-0.5\"]\nmodes = [\"decel\"]\nseeds = 100\n");
  std::vector<bpl::Metrics> results(c.runs());
  for (std::size_t i = 0; i < results.size(); ++i) {
    results[i].max_inst_decel_diff = (i % 2 ? -1.0 : 1.0) * static_cast<double>(i + 1) / 100;  // 0.01 .. 1.00
    results[i].stopped = i != 7;
  }
  const auto s = bpl::summarise(c, results);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].runs, 100u);
  EXPECT_EQ(s[0].not_stopped, 1u);
  const auto& d = s[0].metrics[0];
  ASSERT_EQ(bpl::kCampaignMetrics[0].name, "max_inst_decel_diff");
  EXPECT_DOUBLE_EQ(d.p50, 0.50);
  EXPECT_DOUBLE_EQ(d.p95, 0.95);
  EXPECT_DOUBLE_EQ(d.p99, 0.99);
  EXPECT_DOUBLE_EQ(d.worst, -1.00);
  EXPECT_EQ(d.worst_run, 99u);
}

TEST(CampaignSummary, TheHeatMapCellIsTheWorstOfItsRuns) {
  const auto c = campaign(kGrid);
  std::vector<bpl::Metrics> results(c.runs());
  for (std::size_t i = 0; i < results.size(); ++i) results[i].max_inst_decel_diff = -static_cast<double>(i);
  const auto h = bpl::heat_map(c, results, "friction.constant", "train.load");
  EXPECT_EQ(h.x_values, (std::vector<std::string>{"0.3", "0.4", "0.5"}));
  EXPECT_EQ(h.y_values, (std::vector<std::string>{"\"AW0\"", "\"AW3\""}));
  ASSERT_EQ(h.cells.size(), 2u);
  for (std::size_t m = 0; m < 2; ++m)
    for (std::size_t y = 0; y < 2; ++y)
      for (std::size_t x = 0; x < 3; ++x) {
        double worst = 0;
        for (std::size_t i = 0; i < c.runs(); ++i) {
          const auto r = c.run(i);
          if (static_cast<std::size_t>(r.mode) == m && c.grid_value(r, 0) == x && c.grid_value(r, 1) == y)
            worst = std::max(worst, static_cast<double>(i));
        }
        // modes: nominal (0) then decel (1); Mode::nominal is 0 and Mode::decel 1.
        EXPECT_EQ(h.cells[m][y][x], worst);
      }
}
