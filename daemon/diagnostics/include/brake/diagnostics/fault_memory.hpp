#pragma once
// The gateway's fault memory: one record per DTC of proto/dtc.hpp, with ISO
// 14229's status byte, first and last occurrence, the number of onsets and a
// snapshot of the train at the last onset. An operation cycle is one run of
// the daemon. Pure: time is an argument, no heap.
#include <array>
#include <bitset>
#include <cstdint>

#include "brake/control/controller.hpp"
#include "brake/proto/dtc.hpp"

namespace brake::diagnostics {

// ISO 14229-1 D.2, DTCStatusMask.
namespace status_bit {
inline constexpr std::uint8_t test_failed = 1u << 0;
inline constexpr std::uint8_t test_failed_this_cycle = 1u << 1;
inline constexpr std::uint8_t pending = 1u << 2;
inline constexpr std::uint8_t confirmed = 1u << 3;
inline constexpr std::uint8_t not_completed_since_clear = 1u << 4;
inline constexpr std::uint8_t failed_since_clear = 1u << 5;
inline constexpr std::uint8_t not_completed_this_cycle = 1u << 6;
inline constexpr std::uint8_t warning_indicator = 1u << 7;
inline constexpr std::array<const char*, 8> kNames{
    "test_failed", "failed_this_cycle", "pending", "confirmed", "not_completed_since_clear",
    "failed_since_clear", "not_completed_this_cycle", "warning_indicator"};
}  // namespace status_bit

struct Snapshot {
  double speed_mps = 0;
  std::uint8_t mode = 0;  // proto::GatewayMode
  double target_decel_mps2 = 0;
  double measured_decel_mps2 = 0;
  double beta_hat = 0;
  std::uint8_t bogie_count = 0;
  std::array<double, proto::kMaxBogies> target_pressure_pa{};
  std::array<double, proto::kMaxBogies> measured_pressure_pa{};
  bool operator==(const Snapshot&) const = default;
};

// CLOCK_MONOTONIC (within one boot) and CLOCK_REALTIME, in seconds.
struct Occurrence {
  double monotonic_s = 0;
  double wall_s = 0;
  bool operator==(const Occurrence&) const = default;
};

struct DtcRecord {
  std::uint8_t status = status_bit::not_completed_since_clear | status_bit::not_completed_this_cycle;
  std::uint32_t occurrences = 0;
  std::uint16_t cycles_since_failure = 0;  // operation cycles ended without a failure: aging
  Occurrence first, last;
  Snapshot snapshot;  // at the last onset
  bool operator==(const DtcRecord&) const = default;
};

struct FaultImage {
  std::uint32_t operation_cycle = 0;
  std::uint64_t sequence = 0;  // +1 per change: the writer and tests tell images apart
  std::array<DtcRecord, proto::kDtcCount> records{};
  bool operator==(const FaultImage&) const = default;
};

using ActiveDtcs = std::bitset<proto::kDtcCount>;

class FaultMemory {
 public:
  static constexpr double kConfirmS = 1.0;            // active this long: confirmed
  static constexpr std::uint16_t kAgingCycles = 40;   // cycles without a failure: no longer confirmed

  // A new operation cycle on what the last one left (a default image: empty).
  void begin_cycle(const FaultImage& stored) noexcept;
  // One period. True when a record changed in a way worth keeping: an onset,
  // a confirmation, a fault gone.
  bool update(const ActiveDtcs& active, const Snapshot& snapshot, const Occurrence& now) noexcept;
  // ClearDiagnosticInformation: every record, or one, back to never failed.
  // A fault still active has its onset again in the next update.
  void clear() noexcept;
  void clear(std::size_t index) noexcept;
  const FaultImage& image() const noexcept { return image_; }

 private:
  FaultImage image_;
  std::array<double, proto::kDtcCount> active_since_s_{};
};

// The DTCs active this period, from the gateway's fault flags, whether it
// sees a foreign master, and the controller's inputs and status (per-sender
// codes only for the train's bogies and motor cars).
ActiveDtcs active_dtcs(std::uint16_t fault_flags, bool foreign_master, const control::Inputs& inputs,
                       const control::Status& status, const control::TrainConfig& train) noexcept;
Snapshot snapshot_of(const control::Inputs& inputs, const control::Outputs& outputs, std::uint8_t gateway_mode,
                     const control::TrainConfig& train) noexcept;

}  // namespace brake::diagnostics
