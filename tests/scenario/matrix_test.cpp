// The paper's test matrix in lockstep (brake-sim's core) with regression
// bounds: the paper's own envelope for decel (Table 3: average within
// +/-0.1, instantaneous at most 0.12 m/s^2) and the direction and rough size
// of the open-loop error for nominal. Bounds with margin, not exact floats.
#include <gtest/gtest.h>

#include <cmath>

#include "brake/plant/lockstep.hpp"
#include "matrix.hpp"
#include "paper_figures.hpp"
#include "report.hpp"

namespace bc = brake::control;
namespace bpl = brake::plant;

namespace {

struct Row {
  const char* scenario;
  double nominal_avg_lo, nominal_avg_hi;  // our nominal, within half to twice the paper's figure where >= 0.1
};

bpl::Metrics run(const char* name, bc::Mode mode) {
  const auto s = bpl::find_scenario(name, BRAKE_SOURCE_DIR "/plant/scenarios");
  auto m = bpl::run_lockstep(s, mode, brake::config::GatewayConfig{}).metrics;
  EXPECT_TRUE(m.stopped) << name;
  return m;
}

class Table3 : public testing::TestWithParam<Row> {};

}  // namespace

TEST_P(Table3, DecelStaysInThePapersEnvelopeAndNominalShowsTheOpenLoopError) {
  const auto row = GetParam();
  const auto d = run(row.scenario, bc::Mode::decel);
  const auto n = run(row.scenario, bc::Mode::nominal);
  EXPECT_LE(std::abs(d.avg_decel_diff), 0.1) << row.scenario;
  EXPECT_LE(std::abs(d.max_inst_decel_diff), 0.12) << row.scenario;
  EXPECT_GE(n.avg_decel_diff, row.nominal_avg_lo) << row.scenario;
  EXPECT_LE(n.avg_decel_diff, row.nominal_avg_hi) << row.scenario;
  // Closed loop is never worse than open loop on these rows.
  EXPECT_LE(std::abs(d.max_inst_decel_diff), std::abs(n.max_inst_decel_diff)) << row.scenario;
}

INSTANTIATE_TEST_SUITE_P(
    Paper, Table3,
    testing::Values(Row{"friction-0.5", 0.295 / 2, 0.295 * 2},         // paper +0.295
                    Row{"friction-speed", 0.02, 0.25},                   // paper +0.050: direction only
                    Row{"uphill-25", 0.204 / 2, 0.204 * 2},              // paper +0.204
                    Row{"ramp-varying", 0.0, 0.2},                       // paper +0.036: direction only
                    Row{"load-aw3-reported-aw0-actual", 0.188 / 2, 0.188 * 2},
                    Row{"pressure-sensor-5pct", -0.137 * 2, -0.137 / 2},
                    Row{"ed-feedback-10pct", -0.2, -0.02},               // paper -0.061: direction only
                    Row{"combined", 0.131 / 2, 0.131 * 2}),
    [](const testing::TestParamInfo<Row>& param_info) {
      std::string n = param_info.param.scenario;
      for (auto& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

TEST(Table2, WithoutUncertaintiesBothModesAgree) {
  for (const char* name : {"table2-full-service-pneumatic", "table2-fast-blended"}) {
    const auto d = run(name, bc::Mode::decel);
    const auto n = run(name, bc::Mode::nominal);
    EXPECT_LT(std::abs(d.avg_decel_diff - n.avg_decel_diff), 0.01) << name;  // paper: below 0.01
    EXPECT_LT(std::abs(d.avg_decel_diff), 0.05) << name;
  }
}

TEST(Ato, StationStopsTrackTheCommand) {
  for (const char* name : {"ato-1", "ato-2"}) {
    const auto d = run(name, bc::Mode::decel);
    EXPECT_LT(std::abs(d.avg_decel_diff), 0.05) << name;
  }
}

// Table 4 counts valve actions per kind of test over 12 to 84 test groups; one
// scenario on one noise seed varies by +/-15 % (ramp-varying alone: +21 to +50 %
// over seeds 1-8). Summed per kind over five noise seeds, as groups, decel may
// add no more valve actions than the paper's rate for that kind.
TEST(Table4, ValveActionsPerKindOfTestRiseNoMoreThanThePapersRates) {
  const auto scenarios = bpl::table4_groups(BRAKE_SOURCE_DIR "/plant/scenarios", 5);
  const auto rows = bpl::run_matrix(scenarios, brake::config::GatewayConfig{}, false);
  const auto table = bpl::valve_rates_by_kind(scenarios, rows);
  EXPECT_EQ(table.size(), 6u);
  for (const auto& kind : table) {
    EXPECT_GT(kind.nominal, 5 * 150u) << kind.kind;  // the loop does act: some 200 openings per stop
    EXPECT_LE(kind.rate(), kind.paper_rate) << kind.kind << ": " << kind.decel << " against " << kind.nominal;
  }
}

// brake-sim --all's table may not depend on --jobs: each run is a model of
// its own, and row i holds scenario i's two runs whichever threads took them.
// Under ThreadSanitizer (scripts/test), four threads race for six runs.
TEST(Matrix, EveryRowIsItsScenariosOwnRunsOnOneThreadAndOnFour) {
  std::vector<bpl::Scenario> scenarios;
  for (const char* name : {"friction-0.5", "ato-1", "antiskid-low-adhesion"})
    scenarios.push_back(bpl::find_scenario(name, BRAKE_SOURCE_DIR "/plant/scenarios"));
  const auto config = brake::config::GatewayConfig{};
  for (unsigned threads : {1u, 4u}) {
    const auto rows = bpl::run_matrix(scenarios, config, false, threads);
    ASSERT_EQ(rows.size(), scenarios.size());
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const auto& s = scenarios[i];
      EXPECT_EQ(bpl::metrics_json(s.name, "decel", rows[i].decel.metrics),
                bpl::metrics_json(s.name, "decel", bpl::run_lockstep(s, bc::Mode::decel, config).metrics))
          << threads << " threads";
      EXPECT_EQ(bpl::metrics_json(s.name, "nominal", rows[i].nominal.metrics),
                bpl::metrics_json(s.name, "nominal", bpl::run_lockstep(s, bc::Mode::nominal, config).metrics))
          << threads << " threads";
    }
  }
}

// ATO's targets are often covered by ED alone; the EP share left over is ED's
// feedback noise, and with empty cylinders it toggled the targets between 0 and
// the return spring's pressure every period: 1,170 valve actions for ato-1
// against some 200 for a service stop. With the cylinders waiting at the
// spring's pressure while ED brakes, an ATO stop costs what a service stop does, in every mode.
TEST(Ato, AStationStopWearsTheValvesNoMoreThanAServiceStopInEveryMode) {
  for (const char* name : {"ato-1", "ato-2"})
    for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::pi}) {
      const auto m = run(name, mode);
      EXPECT_LT(m.valve_actions, 300u) << name << " mode " << static_cast<int>(mode);
    }
}

// Pneumatic, uphill at a low level: the gradient and the train's resistance
// give nearly what is asked, and each mode's correction takes the force to 0.
// With empty cylinders the targets toggled between 0 and the return spring's
// pressure: 635 valve actions in decel, 1,339 in pi, 786 in adaptive (nominal,
// which over-brakes by the gradient, 30). Waiting at the spring's pressure
// whenever a brake is asked, every mode wears the valves as nominal does, and
// none brakes less than asked for it (the spring's pressure gives no force).
TEST(Valves, WhereTheGradientGivesWhatIsAskedTheCylindersWaitAtTheSpringsPressureInEveryMode) {
  const auto s = bpl::parse_scenario("name = \"uphill-low-level\"\n[train]\nload = \"AW2\"\ninitial_speed_kmh = 60\n"
                                     "ed_enabled = false\n[command]\nmode = \"service\"\nlevel = 16\n"
                                     "[track]\ngradient_per_mille = 18\n",
                                     "uphill-low-level.toml");
  for (auto mode : {bc::Mode::nominal, bc::Mode::decel, bc::Mode::pi, bc::Mode::adaptive}) {
    const auto m = bpl::run_lockstep(s, mode, brake::config::GatewayConfig{}).metrics;
    ASSERT_TRUE(m.stopped) << static_cast<int>(mode);
    EXPECT_LT(m.valve_actions, 100u) << static_cast<int>(mode);
    EXPECT_GE(m.avg_decel_diff, 0.0) << static_cast<int>(mode);
  }
}
