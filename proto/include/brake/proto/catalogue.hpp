#pragma once
// The CAN protocol of the brake gateway, defined once. The codec, brake.dbc
// (brakectl dbc) and brakectl decode/encode/busload all read this table.
//
// Layout of every frame (classic CAN, DLC 8, Intel byte order):
//   byte 0       CRC-8 SAE J1850 over the 2-byte data ID (CAN ID, little-endian)
//                and bytes 1..7 (AUTOSAR E2E profile 1 style)
//   bits 8..11   alive counter, +1 mod 16 per frame of one sender
//   bits 12..63  the message's signals
//
// IDs: the family is ID & 0x700, the node address the low bits, so
// `candump can0,200:700` shows all bogie feedback and kernel filters select families.
//   0x100         BrakeCommand          TCMS -> gateway
//   0x200 + 2c+b  BogieFeedback (car c, bogie b, 0-based)  bogie unit -> gateway
//   0x300 + c     EdFeedback            traction unit of motor car c -> gateway
//   0x400 + c     CarTarget             gateway -> bogie units and traction unit of car c
//   0x500..0x502  GatewayStatus, GatewayHealth, GatewaySupervision   gateway node 0 -> TCMS and diagnosis
//   0x508..0x50A  the same of gateway node 1 (hot standby: GatewayStatus_N1 ...)
// All physical values are SI: m/s, m/s^2, Pa, N.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace brake::proto {

inline constexpr std::size_t kMaxCars = 8;
inline constexpr std::size_t kBogiesPerCar = 2;
inline constexpr std::size_t kAxlesPerBogie = 2;
inline constexpr std::size_t kMaxBogies = kMaxCars * kBogiesPerCar;
inline constexpr std::size_t kMaxGatewayNodes = 2;
inline constexpr std::uint32_t kNodeIdStride = 8;  // node n's status frames are 0x500 + 8n ..
inline constexpr std::uint8_t kFrameLength = 8;
inline constexpr std::size_t kMaxSignals = 12;
inline constexpr std::uint8_t kCounterModulo = 16;
inline constexpr std::uint8_t kPayloadStartBit = 12;

struct ValueName {
  int value;
  std::string_view name;
};

struct SignalSpec {
  std::string_view name;
  std::uint8_t start_bit;  // Intel (little-endian) bit numbering
  std::uint8_t length;
  double factor;
  double offset;
  double minimum;  // physical range; a decoded value outside it is implausible
  double maximum;
  std::string_view unit;
  std::string_view comment;
  std::span<const ValueName> values = {};
  double raw_per_unit = 1 / factor;  // the encoder multiplies: a division per signal costs 4x more

  constexpr std::uint32_t raw_max() const { return (length >= 32) ? 0xFFFFFFFFu : ((1u << length) - 1u); }
};

enum class Sender : std::uint8_t { tcms, bogie_unit, traction_unit, gateway };

// How instances of a message are addressed in the ID.
enum class Addressing : std::uint8_t { single, per_car, per_bogie, per_node };

enum class MessageKind : std::uint8_t {
  brake_command,
  bogie_feedback,
  ed_feedback,
  car_target,
  gateway_status,
  gateway_health,
  gateway_supervision,
};
inline constexpr std::size_t kMessageKinds = 7;

struct MessageSpec {
  MessageKind kind;
  std::string_view name;
  std::uint16_t base_id;
  Addressing addressing;
  Sender sender;
  std::span<const SignalSpec> signals;
  std::string_view comment;

  constexpr std::size_t instances() const {
    switch (addressing) {
      case Addressing::single: return 1;
      case Addressing::per_car: return kMaxCars;
      case Addressing::per_bogie: return kMaxBogies;
      case Addressing::per_node: return kMaxGatewayNodes;
    }
    return 1;
  }
  constexpr std::uint32_t stride() const { return addressing == Addressing::per_node ? kNodeIdStride : 1; }
  constexpr std::uint32_t id(std::size_t instance) const {
    return base_id + static_cast<std::uint32_t>(instance) * stride();
  }
};

// ---- signal indices, in catalogue order --------------------------------------
namespace brake_command {
enum Signal : std::size_t { brake_mode, service_level, ato_target_decel, emergency_traction, traction_request, count };
}
namespace bogie_feedback {
enum Signal : std::size_t {
  axle1_speed, axle2_speed, cylinder_pressure, load_pressure, axle1_slide, axle2_slide, backup_active, count
};
}
namespace ed_feedback {
enum Signal : std::size_t { ed_force_achieved, ed_force_available, ed_fault, tractive_effort, count };
}
namespace car_target {
enum Signal : std::size_t { bogie1_target_pressure, bogie2_target_pressure, ed_force_request, emergency, node, count };
}
namespace gateway_status {
enum Signal : std::size_t {
  mode, beta_hat, beta_hat_final, target_decel, measured_decel, brake_active, degraded, count
};
}
namespace gateway_health {
enum Signal : std::size_t {
  fault_flags, rejected_frames, overruns, bus_errors, tx_dropped, restarts, count
};
}
namespace gateway_supervision {
enum Signal : std::size_t {
  failed_bogies, decel_error, load_ratio, holding_brake, rollback, node, role, priority, foreign_master, ready, count
};
}

// Values of BrakeCommand.brake_mode.
enum class BrakeMode : std::uint8_t { release = 0, service = 1, fast = 2, emergency = 3, ato = 4 };
// Values of GatewayStatus.mode.
enum class GatewayMode : std::uint8_t { offline = 0, nominal = 1, decel = 2, pi = 3, adaptive = 4 };
// Values of GatewaySupervision.role (hot standby).
enum class GatewayRole : std::uint8_t { single = 0, listening = 1, standby = 2, master = 3 };

// Bits of GatewayHealth.fault_flags.
enum FaultBit : std::uint16_t {
  fault_command_stale = 1u << 0,
  fault_speed_stale = 1u << 1,
  fault_pressure_stale = 1u << 2,
  fault_load_stale = 1u << 3,
  fault_ed_stale = 1u << 4,
  fault_frame_rejected = 1u << 5,
  fault_bus_error = 1u << 6,
  fault_bus_off = 1u << 7,
  fault_interface_down = 1u << 8,
  fault_overrun = 1u << 9,
  fault_tx_dropped = 1u << 10,
  fault_output_limited = 1u << 11,
  fault_decel_shortfall = 1u << 12,
  fault_decel_excess = 1u << 13,
  fault_load_implausible = 1u << 14,
  fault_bogie_fault = 1u << 15,
};
inline constexpr std::array<ValueName, 16> kFaultBitNames{{
    {0, "command_stale"}, {1, "speed_stale"}, {2, "pressure_stale"}, {3, "load_stale"},
    {4, "ed_stale"}, {5, "frame_rejected"}, {6, "bus_error"}, {7, "bus_off"},
    {8, "interface_down"}, {9, "overrun"}, {10, "tx_dropped"}, {11, "output_limited"},
    {12, "decel_shortfall"}, {13, "decel_excess"}, {14, "load_implausible"}, {15, "bogie_fault"},
}};

inline constexpr std::array<ValueName, 5> kBrakeModeNames{{
    {0, "release"}, {1, "service"}, {2, "fast"}, {3, "emergency"}, {4, "ato"}}};
inline constexpr std::array<ValueName, 4> kRoleNames{{{0, "single"}, {1, "listening"}, {2, "standby"}, {3, "master"}}};
inline constexpr std::array<ValueName, 5> kGatewayModeNames{{
    {0, "offline"}, {1, "nominal"}, {2, "decel"}, {3, "pi"}, {4, "adaptive"}}};

// ---- signals -------------------------------------------------------------------
inline constexpr std::array<SignalSpec, brake_command::count> kBrakeCommandSignals{{
    {"brake_mode", 12, 3, 1, 0, 0, 4, "", "Requested braking: release, service (level), fast, emergency, ato (continuous target)", kBrakeModeNames},
    {"service_level", 15, 7, 1, 0, 0, 100, "%", "Service brake level in percent of full service (Table 1 curve)"},
    {"ato_target_decel", 22, 11, 0.001, 0, 0, 2.0, "m/s^2", "ATO target deceleration magnitude, used when brake_mode = ato"},
    {"emergency_traction", 33, 1, 1, 0, 0, 1, "", "Emergency traction active (hardwired mode, no deceleration control)"},
    {"traction_request", 34, 1, 1, 0, 0, 1, "", "The driver or ATO asks for traction: the holding brake may release"},
}};

inline constexpr std::array<SignalSpec, bogie_feedback::count> kBogieFeedbackSignals{{
    {"axle1_speed", 12, 15, 0.002, 0, 0, 60, "m/s", "Speed of the bogie's first axle"},
    {"axle2_speed", 27, 15, 0.002, 0, 0, 60, "m/s", "Speed of the bogie's second axle"},
    {"cylinder_pressure", 42, 10, 1000, 0, 0, 1000e3, "Pa", "Measured brake cylinder pressure"},
    {"load_pressure", 52, 9, 2000, 0, 0, 1000e3, "Pa", "Air-spring (load) pressure of the bogie"},
    {"axle1_slide", 61, 1, 1, 0, 0, 1, "", "Wheel-slide protection reports axle 1 sliding"},
    {"axle2_slide", 62, 1, 1, 0, 0, 1, "", "Wheel-slide protection reports axle 2 sliding"},
    {"backup_active", 63, 1, 1, 0, 0, 1, "", "Bogie unit brakes on its local backup (targets stale)"},
}};

inline constexpr std::array<SignalSpec, ed_feedback::count> kEdFeedbackSignals{{
    {"ed_force_achieved", 12, 12, 100, 0, 0, 400e3, "N", "Electro-dynamic brake force achieved by the car"},
    {"ed_force_available", 24, 12, 100, 0, 0, 400e3, "N", "Electro-dynamic brake force the car can give now"},
    {"ed_fault", 36, 1, 1, 0, 0, 1, "", "Traction unit reports its ED brake unavailable"},
    {"tractive_effort", 37, 12, 100, 0, 0, 400e3, "N", "Tractive effort the car's traction unit applies"},
}};

inline constexpr std::array<SignalSpec, car_target::count> kCarTargetSignals{{
    {"bogie1_target_pressure", 12, 10, 1000, 0, 0, 1000e3, "Pa", "Target brake cylinder pressure of bogie 1"},
    {"bogie2_target_pressure", 22, 10, 1000, 0, 0, 1000e3, "Pa", "Target brake cylinder pressure of bogie 2"},
    {"ed_force_request", 32, 12, 100, 0, 0, 400e3, "N", "Electro-dynamic brake force requested from the car"},
    {"emergency", 44, 1, 1, 0, 0, 1, "", "Emergency braking: bogie units apply emergency pressure"},
    {"node", 45, 1, 1, 0, 0, 1, "", "The gateway that sent it (hot standby: the master's node)"},
}};

inline constexpr std::array<SignalSpec, gateway_status::count> kGatewayStatusSignals{{
    {"mode", 12, 3, 1, 0, 0, 4, "", "Effective control mode (offline on shutdown)", kGatewayModeNames},
    {"beta_hat", 15, 12, 0.001, -2.048, -2.048, 2.047, "m/s^2", "Estimated lumped disturbance (paper Eq. 10)"},
    {"beta_hat_final", 27, 12, 0.001, -2.048, -2.048, 2.047, "m/s^2", "Disturbance applied after delay, anti-skid and dead zone (Eq. 12)"},
    {"target_decel", 39, 11, 0.001, 0, 0, 2.047, "m/s^2", "Target deceleration magnitude"},
    {"measured_decel", 50, 12, 0.001, -2.048, -2.048, 2.047, "m/s^2", "Measured deceleration from the reference speed"},
    {"brake_active", 62, 1, 1, 0, 0, 1, "", "A brake command is active"},
    {"degraded", 63, 1, 1, 0, 0, 1, "", "Configured mode not available, fell back to nominal"},
}};

inline constexpr std::array<SignalSpec, gateway_health::count> kGatewayHealthSignals{{
    {"fault_flags", 12, 16, 1, 0, 0, 65535, "", "Active faults, one bit each (see VAL_ of fault bits in comments)"},
    {"rejected_frames", 28, 8, 1, 0, 0, 255, "", "Rejected input frames, wrapping count"},
    {"overruns", 36, 8, 1, 0, 0, 255, "", "Control periods that missed their deadline, wrapping count"},
    {"bus_errors", 44, 8, 1, 0, 0, 255, "", "CAN error frames seen, wrapping count"},
    {"tx_dropped", 52, 8, 1, 0, 0, 255, "", "Output frames dropped on a full transmit queue, wrapping count"},
    {"restarts", 60, 4, 1, 0, 0, 15, "", "Socket reopenings after interface loss, wrapping count"},
}};

inline constexpr std::array<SignalSpec, gateway_supervision::count> kGatewaySupervisionSignals{{
    {"failed_bogies", 12, 16, 1, 0, 0, 65535, "", "Bit b: bogie b (BogieFeedback 0x200 + b) does not follow its target; failed until the next release"},
    {"decel_error", 28, 12, 0.001, -2.048, -2.048, 2.047, "m/s^2", "Measured minus target deceleration, as supervision last judged it"},
    {"load_ratio", 40, 9, 0.01, 0, 0, 5.11, "", "Mass the closed loop brakes as over the load reading's (above 1: heavier or weaker pads)"},
    {"holding_brake", 49, 1, 1, 0, 0, 1, "", "Holding brake applied at standstill"},
    {"rollback", 50, 1, 1, 0, 0, 1, "", "The train moved while held: full-service braking until traction is requested"},
    {"node", 51, 1, 1, 0, 0, 1, "", "Which gateway this is (hot standby): its status frames are 0x500 + 8 * node"},
    {"role", 52, 2, 1, 0, 0, 3, "", "Hot standby role: single (no standby), listening (start-up), standby, master (sends CarTarget)", kRoleNames},
    {"priority", 54, 4, 1, 0, 0, 15, "", "Hot standby priority: of two masters the higher one stays"},
    {"foreign_master", 58, 1, 1, 0, 0, 1, "", "A CarTarget or gateway frame that no configured partner sent is on the bus"},
    {"ready", 59, 1, 1, 0, 0, 1, "", "Inputs fresh and bus up: this unit could be master"},
}};

inline constexpr std::array<MessageSpec, kMessageKinds> kCatalogue{{
    {MessageKind::brake_command, "BrakeCommand", 0x100, Addressing::single, Sender::tcms, kBrakeCommandSignals,
     "Train brake command from TCMS/ATO"},
    {MessageKind::bogie_feedback, "BogieFeedback", 0x200, Addressing::per_bogie, Sender::bogie_unit,
     kBogieFeedbackSignals, "Axle speeds, cylinder and load pressure, slide flags of one bogie"},
    {MessageKind::ed_feedback, "EdFeedback", 0x300, Addressing::per_car, Sender::traction_unit, kEdFeedbackSignals,
     "Electro-dynamic brake feedback of one motor car"},
    {MessageKind::car_target, "CarTarget", 0x400, Addressing::per_car, Sender::gateway, kCarTargetSignals,
     "Target cylinder pressures and ED force request for one car"},
    {MessageKind::gateway_status, "GatewayStatus", 0x500, Addressing::per_node, Sender::gateway, kGatewayStatusSignals,
     "Control state of the gateway"},
    {MessageKind::gateway_health, "GatewayHealth", 0x501, Addressing::per_node, Sender::gateway, kGatewayHealthSignals,
     "Faults and counters of the gateway"},
    {MessageKind::gateway_supervision, "GatewaySupervision", 0x502, Addressing::per_node, Sender::gateway,
     kGatewaySupervisionSignals, "Brake-performance supervision: failed bogies, deceleration error, load plausibility"},
}};

constexpr const MessageSpec& spec(MessageKind kind) { return kCatalogue[static_cast<std::size_t>(kind)]; }

// Which message and instance a standard ID is; nullopt for IDs not ours.
struct Address {
  const MessageSpec* message;
  std::uint8_t instance;
};
std::optional<Address> find_address(std::uint32_t id, bool extended) noexcept;
const MessageSpec* find_message(std::string_view name) noexcept;
// "BogieFeedback_C2B1", "EdFeedback_C1", "BrakeCommand": the per-instance name used in DBC and brakectl.
std::optional<Address> find_instance(std::string_view instance_name) noexcept;
// Writes the instance name into `out`, returns its length.
std::size_t instance_name(const MessageSpec& message, std::size_t instance, std::span<char> out) noexcept;
// The DBC node that sends this instance: "Bogie_C2B1", "Tcu_C1", "Tcms", "Gateway".
std::size_t sender_node(const MessageSpec& message, std::size_t instance, std::span<char> out) noexcept;
std::optional<std::size_t> find_signal(const MessageSpec& message, std::string_view name) noexcept;

constexpr std::size_t bogie_instance(std::size_t car, std::size_t bogie) { return car * kBogiesPerCar + bogie; }

// The layout is checked where it is written.
constexpr bool layout_is_valid(const MessageSpec& m) {
  std::uint64_t used = 0xFFF;  // CRC and counter
  if (m.signals.size() > kMaxSignals) return false;
  for (const auto& s : m.signals) {
    if (s.length == 0 || s.start_bit + s.length > 64 || s.start_bit < kPayloadStartBit) return false;
    std::uint64_t bits = ((s.length == 64) ? ~0ull : ((1ull << s.length) - 1)) << s.start_bit;
    if (used & bits) return false;
    used |= bits;
    if (s.minimum < s.offset - 1e-9 || s.maximum > s.offset + s.factor * s.raw_max() + 1e-9) return false;
  }
  return true;
}
static_assert([] {
  for (const auto& m : kCatalogue)
    if (!layout_is_valid(m)) return false;
  for (std::size_t i = 0; i < kCatalogue.size(); ++i)
    if (static_cast<std::size_t>(kCatalogue[i].kind) != i) return false;
  return true;
}(), "catalogue layout: overlapping signals, a range the raw bits cannot hold, or kinds out of order");

}  // namespace brake::proto
