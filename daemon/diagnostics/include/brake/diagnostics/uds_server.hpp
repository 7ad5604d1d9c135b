#pragma once
// The gateway's UDS server (ISO 14229-1), pure: one request in, one response
// out, with the session, the security state and the time as its only state
// and arguments. Services: DiagnosticSessionControl, TesterPresent,
// ReadDataByIdentifier, ReadDTCInformation, SecurityAccess and
// ClearDiagnosticInformation, with the dialect of proto/uds.hpp. The work per
// request is bounded: at most kMaxDidsPerRequest DIDs, one pass over the DTCs.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "brake/diagnostics/fault_memory.hpp"
#include "brake/proto/uds.hpp"

namespace brake::diagnostics {

// The gateway's live values, published by the loop every period.
struct LiveValues {
  Snapshot train;  // speed, mode, decelerations, beta_hat, pressures
  std::uint16_t fault_flags = 0;
  std::uint64_t periods = 0, overruns = 0, late_periods = 0;
  double worst_latency_s = 0;
  std::uint64_t rejected_frames = 0, bus_errors = 0, tx_dropped = 0;
};

// What does not change while the daemon runs.
struct UdsIdentity {
  std::string_view software_version;
  std::uint32_t configuration_crc = 0;
  std::uint8_t cars = 0, bogies = 0;
  std::uint16_t motor_cars_mask = 0;
  std::uint8_t control_mode = 0;  // control::Mode
  double period_s = 0;
  double tare_mass_kg = 0, aw3_mass_kg = 0;
};

struct UdsRequest {
  std::span<const std::uint8_t> bytes;
  double now_s = 0;  // monotonic
  std::array<std::uint8_t, proto::uds::kSeedBytes> entropy{};  // fresh random bytes: a seed, when one is asked for
};

// A ClearDiagnosticInformation the server accepted: the shell has the loop,
// which owns the fault memory, carry it out before the response goes.
struct ClearRequest {
  std::optional<std::size_t> dtc;  // none: every DTC
};

struct UdsAnswer {
  std::size_t length = 0;  // response bytes; 0: no response (suppressed)
  std::optional<ClearRequest> clear;
};

class UdsServer {
 public:
  // The largest response: an ISO-TP message of classic CAN.
  static constexpr std::size_t kMaxResponse = 4095;

  // `secret`: the SecurityAccess secret (empty: SecurityAccess is refused with
  // conditionsNotCorrect, and so nothing can be cleared).
  UdsServer(const UdsIdentity& identity, std::vector<std::uint8_t> secret, double session_timeout_s);

  UdsAnswer handle(const UdsRequest& request, const LiveValues& live, const FaultImage& faults,
                   std::span<std::uint8_t, kMaxResponse> response) noexcept;
  // The negative response the shell sends when an accepted request cannot be
  // carried out after all (a clear the loop did not acknowledge).
  static std::size_t negative(std::uint8_t service, std::uint8_t code, std::span<std::uint8_t, kMaxResponse> response) noexcept;

  proto::uds::Session session() const noexcept { return session_; }
  bool unlocked() const noexcept { return unlocked_; }
  std::uint64_t requests() const noexcept { return requests_; }
  std::uint64_t negatives() const noexcept { return negatives_; }
  std::uint64_t unlocks() const noexcept { return unlocks_; }    // right keys
  std::uint64_t lockouts() const noexcept { return lockouts_; }  // third wrong keys in a row

 private:
  class Writer;
  std::uint8_t session_control(std::span<const std::uint8_t> rq, Writer& w) noexcept;
  std::uint8_t tester_present(std::span<const std::uint8_t> rq, Writer& w) noexcept;
  std::uint8_t read_did(std::span<const std::uint8_t> rq, const LiveValues& live, Writer& w) const noexcept;
  std::uint8_t read_dtc(std::span<const std::uint8_t> rq, const FaultImage& faults, Writer& w) const noexcept;
  std::uint8_t security_access(const UdsRequest& rq, Writer& w) noexcept;
  std::uint8_t clear_dtc(std::span<const std::uint8_t> rq, UdsAnswer& answer, Writer& w) const noexcept;
  bool write_did(std::uint16_t id, const LiveValues& live, Writer& w) const noexcept;
  void enter(proto::uds::Session session) noexcept;

  UdsIdentity identity_;
  std::vector<std::uint8_t> secret_;
  double session_timeout_s_;
  proto::uds::Session session_ = proto::uds::Session::default_session;
  double last_request_s_ = 0;
  bool unlocked_ = false;
  std::optional<std::array<std::uint8_t, proto::uds::kSeedBytes>> seed_;  // sent, waiting for its key
  int failed_keys_ = 0;
  double locked_out_until_s_ = -1e300;
  std::uint64_t requests_ = 0, negatives_ = 0, unlocks_ = 0, lockouts_ = 0;
};

// The snapshot as the train_state and bogie_pressures DIDs carry it.
std::array<double, 5> train_state_values(const Snapshot& s) noexcept;
std::array<double, 1 + 2 * proto::uds::kDidBogies> bogie_pressure_values(const Snapshot& s) noexcept;
// And back: the snapshot those two DIDs' values describe (a tester's side).
Snapshot snapshot_of_dids(std::span<const double> train_state, std::span<const double> bogie_pressures) noexcept;

}  // namespace brake::diagnostics
