#pragma once
// Diagnostic trouble codes: one per fault the gateway knows, defined once here
// for the fault memory, its file, UDS and `brakectl dtc-table`. Each
// GatewayHealth fault bit has a train-level code, as has a foreign master on
// the bus (GatewaySupervision); faults of one sender (a
// bogie unit's feedback, a traction unit's feedback, a bogie that does not
// follow) also have one code per sender.
//
// A code is ISO 14229's three bytes: the two bytes of an ISO 15031-6 code (a
// letter, U for communication and C for the brake, and four hex digits) and a
// failure type byte (0x87 missing message, 0x88 bus off, ...). Shown as
// "U1110-87". Instance i of a per-bogie or per-car code adds i to its digits.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "brake/proto/catalogue.hpp"

namespace brake::proto {

enum class DtcScope : std::uint8_t { train, bogie, car };

struct DtcSpec {
  std::string_view name;
  char system;                // 'U' or 'C'
  std::uint16_t digits;       // the four hex digits of instance 0
  std::uint8_t failure_type;  // ISO 14229-1 Annex D failure type byte
  DtcScope scope;
  int fault_bit;   // the GatewayHealth bit it stands for; -1 for a per-sender code
  bool warning;    // asks for the driver's warning indicator (status bit 7) while active
  std::string_view meaning;
  std::string_view action;  // what the gateway does meanwhile
};

inline constexpr std::array<DtcSpec, 20> kDtcSpecs{{
    {"command_stale", 'U', 0x1100, 0x87, DtcScope::train, 0, true, "BrakeCommand older than timeouts.command_ms",
     "full-service braking"},
    {"speed_stale", 'U', 0x1101, 0x87, DtcScope::train, 1, false, "too few axle speeds fresh",
     "closed loop holds, then degraded nominal"},
    {"pressure_stale", 'U', 0x1102, 0x87, DtcScope::train, 2, false, "a cylinder pressure not fresh",
     "closed loop holds, then degraded nominal"},
    {"load_stale", 'U', 0x1103, 0x87, DtcScope::train, 3, false, "a load reading not fresh", "assumes AW3"},
    {"ed_stale", 'U', 0x1104, 0x87, DtcScope::train, 4, false, "an EdFeedback not fresh",
     "ED counted as zero: EP brakes alone"},
    {"frame_rejected", 'U', 0x1200, 0x81, DtcScope::train, 5, false,
     "an input frame failed length, CRC, range, counter or sender", "frame dropped and counted"},
    {"bus_error", 'U', 0x1300, 0x00, DtcScope::train, 6, false, "CAN error frames", "counted"},
    {"bus_off", 'U', 0x1300, 0x88, DtcScope::train, 7, true, "the CAN controller is bus-off",
     "nothing sent until it restarts; bogie units on backup"},
    {"interface_down", 'U', 0x1301, 0x00, DtcScope::train, 8, true, "the CAN interface is down",
     "reopened every 100 ms; bogie units on backup"},
    {"overrun", 'C', 0x1500, 0x00, DtcScope::train, 9, false, "the control loop missed its period",
     "counted; the watchdog is not fed when it persists"},
    {"tx_dropped", 'U', 0x1302, 0x00, DtcScope::train, 10, false, "the transmit queue was full",
     "frame dropped; the next period's replaces it"},
    {"output_limited", 'C', 0x1000, 0x00, DtcScope::train, 11, false,
     "more force needed than p_max or adhesion allow", "brakes at the limits"},
    {"decel_shortfall", 'C', 0x1001, 0x00, DtcScope::train, 12, true,
     "deceleration below the target by the shortfall margin", "reported to the TCMS; correction goes on"},
    {"decel_excess", 'C', 0x1002, 0x00, DtcScope::train, 13, false,
     "deceleration above the target by the excess margin", "reported; correction goes on"},
    {"load_implausible", 'C', 0x1003, 0x00, DtcScope::train, 14, false,
     "the load reading disagrees with the mass the loop brakes, or the pads are far weaker than their preset",
     "limits follow the loop's mass, up to AW3+"},
    {"bogie_fault", 'C', 0x1004, 0x00, DtcScope::train, 15, true, "a bogie does not follow its target",
     "the others take its force"},
    {"foreign_master", 'U', 0x1310, 0x00, DtcScope::train, -1, true,
     "a CarTarget or gateway frame that no configured partner sent (GatewaySupervision.foreign_master)",
     "counted and reported; a standby never becomes a second master"},
    {"bogie_feedback_missing", 'U', 0x1110, 0x87, DtcScope::bogie, -1, false,
     "this bogie unit's BogieFeedback missing or invalid", "its bogie braked on its last target"},
    {"ed_feedback_missing", 'U', 0x1130, 0x87, DtcScope::car, -1, false,
     "this car's EdFeedback not fresh", "its ED counted as zero"},
    {"bogie_not_following", 'C', 0x1110, 0x00, DtcScope::bogie, -1, true,
     "this bogie does not follow its target, or is on backup", "failed until the next release"},
}};

constexpr std::size_t dtc_instances(DtcScope scope) {
  return scope == DtcScope::bogie ? kMaxBogies : scope == DtcScope::car ? kMaxCars : 1;
}
constexpr std::size_t dtc_count() {
  std::size_t n = 0;
  for (const auto& s : kDtcSpecs) n += dtc_instances(s.scope);
  return n;
}
inline constexpr std::size_t kDtcCount = dtc_count();

// One code of the table: spec index and instance (bogie or car, 0-based).
struct Dtc {
  std::uint32_t code;
  std::size_t spec;
  std::size_t instance;
};

// The spec of this name (a name not in the table does not compile where constexpr).
constexpr std::size_t dtc_spec(std::string_view name) {
  for (std::size_t s = 0; s < kDtcSpecs.size(); ++s)
    if (kDtcSpecs[s].name == name) return s;
  throw "no such DTC";
}
// Index 0..kDtcCount-1: every spec's instances in table order.
constexpr std::size_t dtc_index(std::size_t spec, std::size_t instance) {
  std::size_t i = 0;
  for (std::size_t s = 0; s < spec; ++s) i += dtc_instances(kDtcSpecs[s].scope);
  return i + instance;
}
Dtc dtc_at(std::size_t index) noexcept;
std::optional<std::size_t> dtc_index_of(std::uint32_t code) noexcept;
// "U1110-87".
std::string dtc_text(std::uint32_t code);
// "train", "car 2", "car 1 bogie 2".
std::string dtc_sender(const Dtc& dtc);
// The table brakectl dtc-table prints: code, name and sender, meaning, action.
std::string dtc_table();

}  // namespace brake::proto
