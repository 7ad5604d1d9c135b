#include "fault_report.hpp"

#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

#include <nlohmann/json.hpp>

#include "brake/diagnostics/fault_memory_file.hpp"
#include "brake/diagnostics/utc_text.hpp"

namespace brakectl {

namespace {

namespace bd = brake::diagnostics;
namespace bp = brake::proto;

std::string utc(double wall_s) { return bd::utc_text(wall_s); }

std::string status_text(std::uint8_t status) {
  std::string out;
  for (std::size_t b = 0; b < bd::status_bit::kNames.size(); ++b)
    if (status & (1u << b)) out += (out.empty() ? "" : " ") + std::string(bd::status_bit::kNames[b]);
  return out;
}

const char* mode_name(std::uint8_t mode) {
  for (const auto& v : bp::kGatewayModeNames)
    if (v.value == mode) return v.name.data();
  return "unknown";
}

nlohmann::json occurrence_json(const bd::Occurrence& o, bool monotonic) {
  nlohmann::json j = {{"wall", utc(o.wall_s)}};
  if (monotonic) j["monotonic_s"] = o.monotonic_s;
  return j;
}

nlohmann::json record_json(std::size_t index, const bd::DtcRecord& r, bool monotonic) {
  const auto dtc = bp::dtc_at(index);
  const auto& s = r.snapshot;
  nlohmann::json bogies = nlohmann::json::array();
  for (std::size_t b = 0; b < s.bogie_count && b < bp::kMaxBogies; ++b)
    bogies.push_back({{"target_pressure_pa", s.target_pressure_pa[b]}, {"measured_pressure_pa", s.measured_pressure_pa[b]}});
  return {{"code", bp::dtc_text(dtc.code)},
          {"name", bp::kDtcSpecs[dtc.spec].name},
          {"sender", bp::dtc_sender(dtc)},
          {"status", r.status},
          {"status_bits", status_text(r.status)},
          {"occurrences", r.occurrences},
          {"cycles_since_failure", r.cycles_since_failure},
          {"first", occurrence_json(r.first, monotonic)},
          {"last", occurrence_json(r.last, monotonic)},
          {"snapshot",
           {{"speed_mps", s.speed_mps},
            {"mode", mode_name(s.mode)},
            {"target_decel_mps2", s.target_decel_mps2},
            {"measured_decel_mps2", s.measured_decel_mps2},
            {"beta_hat", s.beta_hat},
            {"bogies", bogies}}}};
}

}  // namespace

void print_record(std::size_t i, const bd::DtcRecord& r, bool json, bool monotonic) {
  const auto j = record_json(i, r, monotonic);
  if (json) {
    std::cout << j.dump() << "\n";
    return;
  }
  const auto& s = j["snapshot"];
  std::printf("%s %s (%s): 0x%02X %s; %u onsets, first %s, last %s\n", j["code"].get<std::string>().c_str(),
              j["name"].get<std::string>().c_str(), j["sender"].get<std::string>().c_str(), r.status,
              j["status_bits"].get<std::string>().c_str(), r.occurrences, utc(r.first.wall_s).c_str(),
              utc(r.last.wall_s).c_str());
  std::printf("  at the last onset: %.1f km/h, mode %s, target %.2f m/s^2, measured %.2f m/s^2, beta_hat %+.3f\n",
              r.snapshot.speed_mps * 3.6, s["mode"].get<std::string>().c_str(), r.snapshot.target_decel_mps2,
              r.snapshot.measured_decel_mps2, r.snapshot.beta_hat);
  std::printf("  bogies, target/measured kPa:");
  for (std::size_t b = 0; b < r.snapshot.bogie_count && b < bp::kMaxBogies; ++b)
    std::printf(" %zu:%.0f/%.0f", b + 1, r.snapshot.target_pressure_pa[b] * 1e-3,
                r.snapshot.measured_pressure_pa[b] * 1e-3);
  std::printf("\n");
  std::fflush(stdout);
}

int print_fault_memory(const std::string& file, bool json) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::cerr << "brakectl: cannot open " << file << "\n";
    return 1;
  }
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto read = bd::decode_fault_file(bytes);
  if (!read.error.empty()) {
    std::cerr << "brakectl: " << file << ": " << read.error << "\n";
    return 1;
  }
  const auto& image = read.image;
  std::size_t stored = 0;
  for (const auto& r : image.records) stored += r.occurrences > 0;
  if (!json)
    std::cout << file << ": operation cycle " << image.operation_cycle << ", " << stored << " DTCs stored"
              << (read.skipped ? ", " + std::to_string(read.skipped) + " with unknown codes skipped" : "") << "\n";
  for (std::size_t i = 0; i < image.records.size(); ++i)
    if (image.records[i].occurrences > 0) print_record(i, image.records[i], json, true);
  return 0;
}

}  // namespace brakectl
