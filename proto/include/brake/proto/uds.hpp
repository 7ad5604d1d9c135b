#pragma once
// The gateway's UDS (ISO 14229-1) dialect, defined once here for its server in
// brake-gatewayd and its tester, `brakectl uds`: the services and negative
// response codes it uses, its data identifiers with their wire layout, and the
// SecurityAccess seed/key. Multi-byte values are big-endian, as in UDS.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace brake::proto::uds {

namespace sid {
inline constexpr std::uint8_t session_control = 0x10;
inline constexpr std::uint8_t clear_dtc = 0x14;
inline constexpr std::uint8_t read_dtc = 0x19;
inline constexpr std::uint8_t read_did = 0x22;
inline constexpr std::uint8_t security_access = 0x27;
inline constexpr std::uint8_t tester_present = 0x3E;
inline constexpr std::uint8_t negative = 0x7F;
inline constexpr std::uint8_t positive_offset = 0x40;
}  // namespace sid

// Bit 7 of a sub-function byte: the tester wants no positive response.
inline constexpr std::uint8_t kSuppressPositive = 0x80;

namespace nrc {
inline constexpr std::uint8_t service_not_supported = 0x11;
inline constexpr std::uint8_t sub_function_not_supported = 0x12;
inline constexpr std::uint8_t incorrect_length = 0x13;
inline constexpr std::uint8_t response_too_long = 0x14;
inline constexpr std::uint8_t conditions_not_correct = 0x22;
inline constexpr std::uint8_t request_sequence_error = 0x24;
inline constexpr std::uint8_t request_out_of_range = 0x31;
inline constexpr std::uint8_t security_access_denied = 0x33;
inline constexpr std::uint8_t invalid_key = 0x35;
inline constexpr std::uint8_t exceeded_attempts = 0x36;
inline constexpr std::uint8_t time_delay_not_expired = 0x37;
inline constexpr std::uint8_t service_not_in_session = 0x7F;
}  // namespace nrc
// "securityAccessDenied", or "0x5A" for a code not in the list.
std::string nrc_name(std::uint8_t code);

enum class Session : std::uint8_t { default_session = 0x01, extended = 0x03 };
// DiagnosticSessionControl's timing parameters (ISO 14229-2): P2 and P2* of
// the server, and S3, after which a non-default session without requests ends.
inline constexpr std::uint16_t kP2Ms = 50;
inline constexpr std::uint16_t kP2StarMs = 5000;

// ReadDTCInformation sub-functions.
namespace dtc_report {
inline constexpr std::uint8_t number_by_status_mask = 0x01;
inline constexpr std::uint8_t by_status_mask = 0x02;
inline constexpr std::uint8_t snapshot_by_dtc = 0x04;
inline constexpr std::uint8_t extended_data_by_dtc = 0x06;
inline constexpr std::uint8_t supported = 0x0A;
}  // namespace dtc_report
inline constexpr std::uint8_t kDtcFormatIso14229 = 0x01;
inline constexpr std::uint8_t kStatusAvailabilityMask = 0xFF;
inline constexpr std::uint32_t kAllDtcs = 0xFFFFFF;
// Extended data records of a DTC (0x19 0x06).
namespace extended_record {
inline constexpr std::uint8_t occurrences = 0x01;         // u32: onsets since the last clear
inline constexpr std::uint8_t first_last_wall = 0x02;     // u32, u32: UNIX seconds of the first and last onset
inline constexpr std::uint8_t cycles_since_failure = 0x03;  // u16: operation cycles since it last failed (aging)
inline constexpr std::uint8_t all = 0xFF;
}  // namespace extended_record
// The one snapshot record a DTC keeps: the train at its last onset.
inline constexpr std::uint8_t kSnapshotRecord = 0x01;

// SecurityAccess level 1 (sub-functions 0x01 seed, 0x02 key): the key is the
// first 16 bytes of HMAC-SHA-256 of the seed under the configured secret.
inline constexpr std::size_t kSeedBytes = 16;
inline constexpr std::size_t kKeyBytes = 16;
inline constexpr std::uint8_t kRequestSeed = 0x01;
inline constexpr std::uint8_t kSendKey = 0x02;
inline constexpr int kMaxKeyAttempts = 3;    // then exceededNumberOfAttempts
inline constexpr double kLockoutS = 10.0;    // and no seed for this long
inline constexpr std::size_t kMinSecretBytes = 16;
// nullopt only when the crypto library fails.
std::optional<std::array<std::uint8_t, kKeyBytes>> security_key(std::span<const std::uint8_t> secret,
                                                                std::span<const std::uint8_t, kSeedBytes> seed);

// ---- data identifiers ----------------------------------------------------------
// A field: `count` values of `bytes` bytes each; the wire carries
// round(value / scale), saturated to the field's range. Values are SI; a
// person reads them in `display_unit`, value * display_factor.
struct Field {
  std::string_view name;
  std::uint8_t bytes;
  bool is_signed;
  double scale;
  std::uint8_t count = 1;
  std::string_view display_unit = "";
  double display_factor = 1;
};

struct DidSpec {
  std::uint16_t id;
  std::string_view name;
  std::span<const Field> fields;  // empty: the value is text
  std::string_view meaning;
};

namespace did {
inline constexpr std::uint16_t active_session = 0xF186;
inline constexpr std::uint16_t software_version = 0xF195;
inline constexpr std::uint16_t configuration_crc = 0x0100;
inline constexpr std::uint16_t train_configuration = 0x0101;
inline constexpr std::uint16_t train_state = 0x0200;
inline constexpr std::uint16_t bogie_pressures = 0x0201;
inline constexpr std::uint16_t counters = 0x0202;
}  // namespace did
inline constexpr std::size_t kMaxDidsPerRequest = 8;
inline constexpr std::size_t kDidBogies = 16;  // bogie_pressures always has room for proto::kMaxBogies

inline constexpr Field kActiveSessionFields[] = {{"session", 1, false, 1}};
inline constexpr Field kConfigurationCrcFields[] = {{"crc32", 4, false, 1}};
inline constexpr Field kTrainConfigurationFields[] = {
    {"cars", 1, false, 1},
    {"bogies", 1, false, 1},
    {"motor_cars_mask", 2, false, 1},
    {"control_mode", 1, false, 1},
    {"period", 2, false, 1e-6, 1, "ms", 1e3},
    {"tare_mass", 4, false, 1, 1, "t", 1e-3},
    {"aw3_mass", 4, false, 1, 1, "t", 1e-3}};
// Also the layout of the snapshot a DTC keeps.
inline constexpr Field kTrainStateFields[] = {
    {"speed", 2, false, 0.01, 1, "km/h", 3.6},
    {"gateway_mode", 1, false, 1},
    {"target_decel", 2, true, 0.001, 1, "m/s^2"},
    {"measured_decel", 2, true, 0.001, 1, "m/s^2"},
    {"beta_hat", 2, true, 0.001, 1, "m/s^2"}};
inline constexpr Field kBogiePressureFields[] = {
    {"bogies", 1, false, 1},
    {"target_pressure", 2, false, 100, kDidBogies, "kPa", 1e-3},
    {"measured_pressure", 2, false, 100, kDidBogies, "kPa", 1e-3}};
inline constexpr Field kCounterFields[] = {
    {"fault_flags", 2, false, 1},
    {"periods", 4, false, 1},
    {"overruns", 4, false, 1},
    {"worst_latency", 4, false, 1e-6, 1, "us", 1e6},
    {"late_periods", 4, false, 1},
    {"rejected_frames", 4, false, 1},
    {"bus_errors", 4, false, 1},
    {"tx_dropped", 4, false, 1},
    {"uds_requests", 4, false, 1},
    {"uds_negative", 4, false, 1}};

inline constexpr std::array<DidSpec, 7> kDids{{
    {did::active_session, "active_session", kActiveSessionFields, "1 default, 3 extended (ISO 14229-1 C.1)"},
    {did::software_version, "software_version", {}, "brake-gatewayd's version, ASCII"},
    {did::configuration_crc, "configuration_crc", kConfigurationCrcFields,
     "CRC-32 (as zlib's crc32) of the configuration file the daemon read"},
    {did::train_configuration, "train_configuration", kTrainConfigurationFields,
     "the configured train: cars, bogies, motor cars (bit c: car c+1), control mode, period, masses"},
    {did::train_state, "train_state", kTrainStateFields,
     "speed, gateway mode (as GatewayStatus), target and measured deceleration, beta_hat"},
    {did::bogie_pressures, "bogie_pressures", kBogiePressureFields,
     "number of bogies, then each bogie's target and measured cylinder pressure"},
    {did::counters, "counters", kCounterFields,
     "fault flags (as GatewayHealth), loop periods, overruns, worst wake-up latency, periods woken later than half a "
     "period, rejected frames, bus errors, dropped frames, UDS requests and negative responses"},
}};

const DidSpec* find_did(std::uint16_t id) noexcept;
const DidSpec* find_did(std::string_view name) noexcept;
// Bytes of a field-encoded DID's value.
std::size_t did_length(const DidSpec& spec) noexcept;
// Number of values a DID has: the sum of its fields' counts.
std::size_t did_value_count(const DidSpec& spec) noexcept;
// Values (did_value_count of them, in field order) to bytes, into `out`
// (did_length bytes); saturated to each field's range. No heap.
void encode_did(const DidSpec& spec, std::span<const double> values, std::span<std::uint8_t> out) noexcept;
// Bytes to values; nullopt when `bytes` is not did_length long.
std::optional<std::vector<double>> decode_did(const DidSpec& spec, std::span<const std::uint8_t> bytes);
// "speed 43.20 km/h, gateway_mode 2, ..." for a person; text DIDs as text.
std::string format_did(const DidSpec& spec, std::span<const std::uint8_t> bytes);
// The table of DIDs, for docs/diagnosis.md and `brakectl uds --help`.
std::string did_table();

}  // namespace brake::proto::uds
