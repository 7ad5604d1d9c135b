#include "brake/diagnostics/fault_memory.hpp"

namespace brake::diagnostics {

namespace sb = status_bit;

void FaultMemory::begin_cycle(const FaultImage& stored) noexcept {
  image_ = stored;
  ++image_.operation_cycle;
  ++image_.sequence;
  for (auto& r : image_.records) {
    const bool failed_last_cycle = r.status & sb::test_failed_this_cycle;
    if (failed_last_cycle) r.cycles_since_failure = 0;
    else if (r.occurrences > 0 && r.cycles_since_failure < kAgingCycles) ++r.cycles_since_failure;
    std::uint8_t s = r.status & (sb::confirmed | sb::failed_since_clear | sb::not_completed_since_clear);
    if (failed_last_cycle) s |= sb::pending;  // pending: failed this cycle or the last one
    if (r.cycles_since_failure >= kAgingCycles) s &= static_cast<std::uint8_t>(~sb::confirmed);
    r.status = s | sb::not_completed_this_cycle;
  }
}

bool FaultMemory::update(const ActiveDtcs& active, const Snapshot& snapshot, const Occurrence& now) noexcept {
  bool changed = false;
  for (std::size_t i = 0; i < image_.records.size(); ++i) {
    auto& r = image_.records[i];
    // Every code is tested every period.
    r.status &= static_cast<std::uint8_t>(~(sb::not_completed_this_cycle | sb::not_completed_since_clear));
    const bool failed = r.status & sb::test_failed;
    if (active[i] && !failed) {
      r.status |= sb::test_failed | sb::test_failed_this_cycle | sb::pending | sb::failed_since_clear;
      if (proto::kDtcSpecs[proto::dtc_at(i).spec].warning) r.status |= sb::warning_indicator;
      if (r.occurrences == 0) r.first = now;
      if (r.occurrences < UINT32_MAX) ++r.occurrences;
      r.last = now;
      r.snapshot = snapshot;
      active_since_s_[i] = now.monotonic_s;
      changed = true;
    } else if (active[i] && !(r.status & sb::confirmed) && now.monotonic_s - active_since_s_[i] >= kConfirmS) {
      r.status |= sb::confirmed;
      r.cycles_since_failure = 0;
      changed = true;
    } else if (!active[i] && failed) {
      r.status &= static_cast<std::uint8_t>(~(sb::test_failed | sb::warning_indicator));
      changed = true;
    }
  }
  if (changed) ++image_.sequence;
  return changed;
}

void FaultMemory::clear() noexcept {
  const auto cycle = image_.operation_cycle;
  const auto sequence = image_.sequence;
  image_ = FaultImage{};
  image_.operation_cycle = cycle;
  image_.sequence = sequence + 1;
}

void FaultMemory::clear(std::size_t index) noexcept {
  if (index >= image_.records.size()) return;
  image_.records[index] = DtcRecord{};
  ++image_.sequence;
}

ActiveDtcs active_dtcs(std::uint16_t fault_flags, bool foreign_master, const control::Inputs& inputs,
                       const control::Status& status, const control::TrainConfig& train) noexcept {
  static constexpr auto kForeignMaster = proto::dtc_spec("foreign_master");
  static constexpr auto kFeedbackMissing = proto::dtc_spec("bogie_feedback_missing");
  static constexpr auto kNotFollowing = proto::dtc_spec("bogie_not_following");
  static constexpr auto kEdMissing = proto::dtc_spec("ed_feedback_missing");
  ActiveDtcs active;
  for (std::size_t s = 0; s < proto::kDtcSpecs.size(); ++s)
    if (const int bit = proto::kDtcSpecs[s].fault_bit; bit >= 0) active[proto::dtc_index(s, 0)] = fault_flags & (1u << bit);
  active[proto::dtc_index(kForeignMaster, 0)] = foreign_master;
  for (std::size_t b = 0; b < train.bogie_count(); ++b) {
    const auto& in = inputs.bogies[b];
    active[proto::dtc_index(kFeedbackMissing, b)] = !in.speed_valid || !in.pressure_valid || !in.load_valid;
    active[proto::dtc_index(kNotFollowing, b)] = status.failed_bogies & (1u << b);
  }
  for (std::size_t c = 0; c < train.car_count; ++c)
    active[proto::dtc_index(kEdMissing, c)] = train.cars[c].motor && !inputs.ed[c].valid;
  return active;
}

Snapshot snapshot_of(const control::Inputs& inputs, const control::Outputs& outputs, std::uint8_t gateway_mode,
                     const control::TrainConfig& train) noexcept {
  Snapshot s;
  s.speed_mps = outputs.status.reference_speed_mps;
  s.mode = gateway_mode;
  s.target_decel_mps2 = outputs.status.target_decel_mps2;
  s.measured_decel_mps2 = outputs.status.measured_decel_mps2;
  s.beta_hat = outputs.status.beta_hat;
  s.bogie_count = static_cast<std::uint8_t>(train.bogie_count());
  for (std::size_t b = 0; b < train.bogie_count(); ++b) {
    s.target_pressure_pa[b] = outputs.target_pressure_pa[b];
    s.measured_pressure_pa[b] = inputs.bogies[b].cylinder_pressure_pa;
  }
  return s;
}

}  // namespace brake::diagnostics
