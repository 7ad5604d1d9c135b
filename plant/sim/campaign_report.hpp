#pragma once
// brake-sim --campaign's shell: every run through run_lockstep on the
// matrix's threads, then the summary table, the runs as JSON lines and the
// worst cases as scenario files that brake-sim --scenario reruns.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "brake/plant/campaign_summary.hpp"
#include "brake/plant/lockstep.hpp"

namespace brake::plant {

// results[i] is run i's, without its trace; runs whose scenario names no train run on `train`.
std::vector<RunResult> run_campaign(const Campaign& campaign, const config::GatewayConfig& train, unsigned threads);
std::vector<Metrics> metrics_of(const std::vector<RunResult>& results);

// Per mode, in the campaign's order: the bogies the model made faulty (a
// transducer stuck, a cut-out begun), how many of them the gateway failed, and
// the bogies it failed that the model did not fault (a leak, a slow cylinder,
// or a false alarm), summed over the runs.
struct SupervisionTally {
  control::Mode mode = control::Mode::decel;
  unsigned faulty = 0, found = 0, failed_not_faulty = 0;
};
std::vector<SupervisionTally> tally_supervision(const Campaign& campaign, const std::vector<RunResult>& results);

void print_campaign_summary(std::ostream& out, const Campaign& campaign, const std::vector<ModeSummary>& summary,
                            const std::vector<SupervisionTally>& supervision);
// Its metrics, what the gateway raised and failed, what the model made faulty (run_json), its parameters.
nlohmann::json campaign_run_json(const Campaign& campaign, std::size_t run, const RunResult& result);
// One scenario file per mode and metric, the run of its worst value: DIR/CAMPAIGN-MODE-METRIC.toml. Returns the files.
std::vector<std::filesystem::path> write_worst_cases(const std::filesystem::path& dir, const Campaign& campaign,
                                                     const std::vector<ModeSummary>& summary);

}  // namespace brake::plant
