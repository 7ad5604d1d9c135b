// The cost of one control period, against train size: the frame set through
// the codec, the control step alone, the whole cycle as brake-gatewayd runs
// it, and brake-sim's throughput on the paper's matrix.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "brake/gateway/gateway.hpp"
#include "brake/plant/campaign.hpp"
#include "brake/plant/lockstep.hpp"
#include "brake/plant/train_bus.hpp"
#include "brake/proto/codec.hpp"
#include "campaign_report.hpp"
#include "paper_figures.hpp"
#include "matrix.hpp"
#include "report.hpp"
#include "trains.hpp"

namespace bc = brake::control;
namespace bp = brake::proto;
namespace bpl = brake::plant;

namespace {

constexpr double kPeriod = 0.010;

// One period's frames of a braking train, for each of the 16 counter values,
// so that replaying them in order passes the E2E checks.
struct FrameSets {
  bc::Config config;
  bpl::Scenario scenario;
  std::vector<std::vector<bp::Frame>> inputs;  // train -> gateway
  std::vector<std::vector<bp::Frame>> outputs;  // gateway -> train

  explicit FrameSets(std::size_t cars) : config(brake::bench::train_of(cars)) {
    bpl::TrainModel model(config.train, scenario);
    bpl::TrainBus bus(config.train, scenario);
    brake::gateway::Gateway gateway(config, {});
    for (int k = 0; k < bp::kCounterModulo; ++k) {
      const auto in = bus.frames(model, true);
      inputs.emplace_back(in.begin(), in.end());
      for (const auto& f : in) gateway.receive(f, k * kPeriod);
      const auto out = gateway.step(k * kPeriod);
      outputs.emplace_back(out.begin(), out.end());
      for (int s = 0; s < 10; ++s) model.step(bus.targets(k * kPeriod));
    }
  }
};

void BM_CodecFrameSet(benchmark::State& state) {
  const FrameSets sets(static_cast<std::size_t>(state.range(0)));
  std::size_t frames = 0;
  for (auto _ : state) {
    // Decode every frame of the period and encode it again from its values.
    for (const auto* set : {&sets.inputs[0], &sets.outputs[0]}) {
      for (const auto& f : *set) {
        bp::Decoded d;
        benchmark::DoNotOptimize(bp::unpack(f, d));
        bp::Frame again;
        benchmark::DoNotOptimize(
            bp::pack(*d.message, d.instance, d.counter, {d.values.data(), d.message->signals.size()}, again));
        ++frames;
      }
    }
  }
  state.counters["frames"] = static_cast<double>(sets.inputs[0].size() + sets.outputs[0].size());
  benchmark::DoNotOptimize(frames);
}

void BM_ControlStep(benchmark::State& state) {
  const auto config = brake::bench::train_of(static_cast<std::size_t>(state.range(0)));
  bpl::Scenario scenario;
  bpl::TrainModel model(config.train, scenario);
  bpl::TrainBus bus(config.train, scenario);
  brake::gateway::InputImage image(config.train, {});
  for (const auto& f : bus.frames(model, true)) image.receive(f, 0);
  const bc::Inputs inputs = image.snapshot(0);
  bc::Controller controller(config);
  for (auto _ : state) benchmark::DoNotOptimize(controller.step(inputs));
}

// What brake-gatewayd does every period once the frames are read: receive
// (decode, E2E, plausibility) all inputs, staleness, the control step, and
// encode all outputs.
void BM_GatewayCycle(benchmark::State& state) {
  const FrameSets sets(static_cast<std::size_t>(state.range(0)));
  brake::gateway::Gateway gateway(sets.config, {});
  double now = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    for (const auto& f : sets.inputs[k]) gateway.receive(f, now);
    benchmark::DoNotOptimize(gateway.step(now).data());
    k = (k + 1) % sets.inputs.size();
    now += kPeriod;
  }
  if (gateway.inputs().rejections().total() != 0) state.SkipWithError("inputs were rejected: the cycle is not the real one");
}

// The train model's 1 ms step under full service, targets fresh: ten of
// them per control period are brake-sim's other share of a period.
void BM_PlantStep(benchmark::State& state) {
  const auto config = brake::bench::train_of(static_cast<std::size_t>(state.range(0)));
  const bpl::Scenario scenario;
  const bpl::TrainModel braking(config.train, scenario);
  bpl::Targets targets;
  targets.fresh = true;
  targets.pressure_pa.fill(250e3);
  bpl::TrainModel model = braking;
  long steps = 0;
  for (auto _ : state) {
    model.step(targets);
    // Back to 140 km/h every 10 simulated seconds, long before the train stops.
    if (++steps == 10'000) {
      steps = 0;
      model = braking;
    }
  }
  benchmark::DoNotOptimize(model.speed_mps());
}

// brake-sim --all: both modes of every paper scenario, in lockstep, on
// `threads` threads.
void paper_matrix(benchmark::State& state, unsigned threads) {
  std::vector<bpl::Scenario> scenarios;
  for (const auto name : bpl::kPaperMatrix)
    scenarios.push_back(bpl::find_scenario(std::string(name), bpl::default_scenario_dir()));
  const brake::config::GatewayConfig config;
  double simulated_s = 0, runs = 0;
  for (auto _ : state) {
    for (const auto& row : bpl::run_matrix(scenarios, config, false, threads))
      simulated_s += row.decel.metrics.stop_time_s + row.nominal.metrics.stop_time_s + row.adaptive.metrics.stop_time_s;
    runs += static_cast<double>(bpl::kMatrixModes * scenarios.size());
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
}

// A campaign of `text` on `threads` threads: its expansion (a scenario
// document per run, parsed), run_lockstep and the summary.
void campaign(benchmark::State& state, const std::string& text, unsigned threads) {
  const auto c = bpl::parse_campaign(text, bpl::default_campaign_dir() + "/bench.toml", bpl::default_scenario_dir(), {});
  double runs = 0;
  for (auto _ : state) {
    const auto results = bpl::run_campaign(c, {}, threads);
    benchmark::DoNotOptimize(bpl::summarise(c, bpl::metrics_of(results)));
    runs += static_cast<double>(results.size());
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
  state.counters["runs"] = static_cast<double>(c.runs());
  state.counters["threads"] = threads;
}

// The paper's matrix as a campaign, on one thread: the very runs of
// BM_PaperMatrixOneThread, so that their runs per second side by side are
// what a campaign adds per run.
void BM_PaperMatrixAsCampaignOneThread(benchmark::State& state) {
  std::string names;
  for (const auto name : bpl::kPaperMatrix) names += (names.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  campaign(state, "name = \"matrix\"\nscenarios = [" + names + "]\nmodes = [\"decel\", \"nominal\", \"adaptive\"]\n", 1);
}

// 10,000 stops from 140 km/h on every core: 5,000 trains of the fleet, both modes.
void BM_TenThousandRunCampaign(benchmark::State& state) {
  campaign(state, "name = \"fleet-10000\"\nscenarios = [\"fleet-train.toml\"]\nseeds = 5000\n", bpl::matrix_threads());
}

// The speed of one run on one core.
void BM_PaperMatrixOneThread(benchmark::State& state) { paper_matrix(state, 1); }
// What brake-sim --all does: one run per core at a time.
void BM_PaperMatrixAllCores(benchmark::State& state) {
  paper_matrix(state, bpl::matrix_threads());
}

}  // namespace

BENCHMARK(BM_CodecFrameSet)->Arg(2)->Arg(8);
BENCHMARK(BM_ControlStep)->Arg(2)->Arg(8);
BENCHMARK(BM_GatewayCycle)->DenseRange(1, 8);
BENCHMARK(BM_PlantStep)->Arg(2)->Arg(8);
BENCHMARK(BM_PaperMatrixOneThread)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_PaperMatrixAllCores)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_PaperMatrixAsCampaignOneThread)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_TenThousandRunCampaign)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
