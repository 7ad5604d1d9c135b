#include "brake/proto/dtc.hpp"

#include <cstdio>

namespace brake::proto {

namespace {

constexpr std::uint32_t system_bits(char system) {
  switch (system) {
    case 'P': return 0;
    case 'C': return 1;
    case 'B': return 2;
    default: return 3;  // 'U'
  }
}

constexpr std::uint32_t code_of(const DtcSpec& s, std::size_t instance) {
  const auto digits = static_cast<std::uint32_t>(s.digits + instance) & 0x3FFFu;
  return ((system_bits(s.system) << 14 | digits) << 8) | s.failure_type;
}

constexpr std::array<Dtc, kDtcCount> make_table() {
  std::array<Dtc, kDtcCount> t{};
  std::size_t i = 0;
  for (std::size_t s = 0; s < kDtcSpecs.size(); ++s)
    for (std::size_t k = 0; k < dtc_instances(kDtcSpecs[s].scope); ++k) t[i++] = {code_of(kDtcSpecs[s], k), s, k};
  return t;
}
constexpr auto kTable = make_table();

}  // namespace

std::string dtc_sender(const Dtc& d) {
  switch (kDtcSpecs[d.spec].scope) {
    case DtcScope::bogie:
      return "car " + std::to_string(d.instance / kBogiesPerCar + 1) + " bogie " +
             std::to_string(d.instance % kBogiesPerCar + 1);
    case DtcScope::car: return "car " + std::to_string(d.instance + 1);
    default: return "train";
  }
}

Dtc dtc_at(std::size_t index) noexcept { return kTable[index]; }

std::optional<std::size_t> dtc_index_of(std::uint32_t code) noexcept {
  for (std::size_t i = 0; i < kTable.size(); ++i)
    if (kTable[i].code == code) return i;
  return std::nullopt;
}

std::string dtc_text(std::uint32_t code) {
  static constexpr char kSystems[] = {'P', 'C', 'B', 'U'};
  char text[16];
  std::snprintf(text, sizeof text, "%c%04X-%02X", kSystems[(code >> 22) & 3u], (code >> 8) & 0x3FFFu, code & 0xFFu);
  return text;
}

std::string dtc_table() {
  std::string out = "code      name                    sender           warning  meaning; action\n";
  for (const auto& d : kTable) {
    const auto& s = kDtcSpecs[d.spec];
    char line[96];
    std::snprintf(line, sizeof line, "%-9s %-23s %-16s %-8s ", dtc_text(d.code).c_str(), std::string(s.name).c_str(),
                  dtc_sender(d).c_str(), s.warning ? "yes" : "no");
    out += line;
    out += std::string(s.meaning) + "; " + std::string(s.action) + "\n";
  }
  return out;
}

}  // namespace brake::proto
