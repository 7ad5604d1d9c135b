#include "brake/diagnostics/uds_server.hpp"

#include <algorithm>
#include <cmath>

namespace brake::diagnostics {

namespace uds = proto::uds;
using uds::Session;

class UdsServer::Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  void put(std::uint8_t b) noexcept {
    if (n_ < out_.size()) out_[n_++] = b;
    else overflow_ = true;
  }
  void put_be(std::uint64_t v, std::size_t bytes) noexcept {
    for (std::size_t i = bytes; i-- > 0;) put(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  // `n` bytes to fill in place; empty (and overflow) when they do not fit.
  std::span<std::uint8_t> reserve(std::size_t n) noexcept {
    if (n_ + n > out_.size()) {
      overflow_ = true;
      return {};
    }
    const auto s = out_.subspan(n_, n);
    n_ += n;
    return s;
  }
  void did(const uds::DidSpec& spec, std::span<const double> values) noexcept {
    put_be(spec.id, 2);
    if (const auto room = reserve(uds::did_length(spec)); !room.empty()) uds::encode_did(spec, values, room);
  }
  std::size_t size() const noexcept { return n_; }
  bool overflow() const noexcept { return overflow_; }
  bool suppressed = false;

 private:
  std::span<std::uint8_t> out_;
  std::size_t n_ = 0;
  bool overflow_ = false;
};

namespace {

std::uint32_t be24(std::span<const std::uint8_t> b) noexcept {
  return std::uint32_t{b[0]} << 16 | std::uint32_t{b[1]} << 8 | b[2];
}

double wall_seconds(const Occurrence& o) noexcept { return std::floor(std::max(0.0, o.wall_s)); }

}  // namespace

std::array<double, 5> train_state_values(const Snapshot& s) noexcept {
  return {s.speed_mps, static_cast<double>(s.mode), s.target_decel_mps2, s.measured_decel_mps2, s.beta_hat};
}

std::array<double, 1 + 2 * uds::kDidBogies> bogie_pressure_values(const Snapshot& s) noexcept {
  std::array<double, 1 + 2 * uds::kDidBogies> v{};
  const std::size_t n = std::min<std::size_t>(s.bogie_count, uds::kDidBogies);
  v[0] = static_cast<double>(n);
  for (std::size_t b = 0; b < n; ++b) {
    v[1 + b] = s.target_pressure_pa[b];
    v[1 + uds::kDidBogies + b] = s.measured_pressure_pa[b];
  }
  return v;
}

Snapshot snapshot_of_dids(std::span<const double> train_state, std::span<const double> bogie_pressures) noexcept {
  Snapshot s;
  if (train_state.size() < 5 || bogie_pressures.size() < 1 + 2 * uds::kDidBogies) return s;
  s.speed_mps = train_state[0];
  s.mode = static_cast<std::uint8_t>(train_state[1]);
  s.target_decel_mps2 = train_state[2];
  s.measured_decel_mps2 = train_state[3];
  s.beta_hat = train_state[4];
  s.bogie_count = static_cast<std::uint8_t>(std::min<double>(bogie_pressures[0], uds::kDidBogies));
  for (std::size_t b = 0; b < uds::kDidBogies && b < s.target_pressure_pa.size(); ++b) {
    s.target_pressure_pa[b] = bogie_pressures[1 + b];
    s.measured_pressure_pa[b] = bogie_pressures[1 + uds::kDidBogies + b];
  }
  return s;
}

UdsServer::UdsServer(const UdsIdentity& identity, std::vector<std::uint8_t> secret, double session_timeout_s)
    : identity_(identity), secret_(std::move(secret)), session_timeout_s_(session_timeout_s) {}

std::size_t UdsServer::negative(std::uint8_t service, std::uint8_t code,
                                std::span<std::uint8_t, kMaxResponse> response) noexcept {
  response[0] = uds::sid::negative;
  response[1] = service;
  response[2] = code;
  return 3;
}

void UdsServer::enter(Session session) noexcept {
  // Every session transition locks the server again (ISO 14229-1 9.4.1).
  session_ = session;
  unlocked_ = false;
  seed_.reset();
}

UdsAnswer UdsServer::handle(const UdsRequest& request, const LiveValues& live, const FaultImage& faults,
                            std::span<std::uint8_t, kMaxResponse> response) noexcept {
  const auto rq = request.bytes;
  if (rq.empty()) return {};
  ++requests_;
  // S3: a non-default session without requests for this long ends.
  if (session_ != Session::default_session && request.now_s - last_request_s_ > session_timeout_s_)
    enter(Session::default_session);
  last_request_s_ = request.now_s;

  UdsAnswer answer;
  Writer w(response);
  const std::uint8_t service = rq[0];
  w.put(static_cast<std::uint8_t>(service + uds::sid::positive_offset));
  std::uint8_t code = 0;
  switch (service) {
    case uds::sid::session_control: code = session_control(rq, w); break;
    case uds::sid::tester_present: code = tester_present(rq, w); break;
    case uds::sid::read_did: code = read_did(rq, live, w); break;
    case uds::sid::read_dtc: code = read_dtc(rq, faults, w); break;
    case uds::sid::security_access: code = security_access(request, w); break;
    case uds::sid::clear_dtc: code = clear_dtc(rq, answer, w); break;
    default: code = uds::nrc::service_not_supported;
  }
  if (!code && w.overflow()) code = uds::nrc::response_too_long;
  if (code) {
    ++negatives_;
    return {negative(service, code, response), std::nullopt};
  }
  answer.length = w.suppressed ? 0 : w.size();
  return answer;
}

std::uint8_t UdsServer::session_control(std::span<const std::uint8_t> rq, Writer& w) noexcept {
  if (rq.size() != 2) return uds::nrc::incorrect_length;
  const std::uint8_t sub = rq[1] & ~uds::kSuppressPositive;
  if (sub != static_cast<std::uint8_t>(Session::default_session) && sub != static_cast<std::uint8_t>(Session::extended))
    return uds::nrc::sub_function_not_supported;
  enter(static_cast<Session>(sub));
  w.put(sub);
  w.put_be(uds::kP2Ms, 2);
  w.put_be(uds::kP2StarMs / 10, 2);  // P2* in units of 10 ms
  w.suppressed = rq[1] & uds::kSuppressPositive;
  return 0;
}

std::uint8_t UdsServer::tester_present(std::span<const std::uint8_t> rq, Writer& w) noexcept {
  if (rq.size() != 2) return uds::nrc::incorrect_length;
  if ((rq[1] & ~uds::kSuppressPositive) != 0) return uds::nrc::sub_function_not_supported;
  w.put(0);
  w.suppressed = rq[1] & uds::kSuppressPositive;
  return 0;
}

bool UdsServer::write_did(std::uint16_t id, const LiveValues& live, Writer& w) const noexcept {
  const auto* spec = uds::find_did(id);
  if (!spec) return false;
  switch (id) {
    case uds::did::active_session: {
      const double v = static_cast<double>(session_);
      w.did(*spec, {&v, 1});
      return true;
    }
    case uds::did::software_version:
      w.put_be(id, 2);
      for (const char c : identity_.software_version) w.put(static_cast<std::uint8_t>(c));
      return true;
    case uds::did::configuration_crc: {
      const double v = identity_.configuration_crc;
      w.did(*spec, {&v, 1});
      return true;
    }
    case uds::did::train_configuration: {
      const double v[] = {double(identity_.cars), double(identity_.bogies), double(identity_.motor_cars_mask),
                          double(identity_.control_mode), identity_.period_s, identity_.tare_mass_kg,
                          identity_.aw3_mass_kg};
      w.did(*spec, v);
      return true;
    }
    case uds::did::train_state: w.did(*spec, train_state_values(live.train)); return true;
    case uds::did::bogie_pressures: w.did(*spec, bogie_pressure_values(live.train)); return true;
    case uds::did::counters: {
      const double v[] = {double(live.fault_flags), double(live.periods), double(live.overruns), live.worst_latency_s,
                          double(live.late_periods), double(live.rejected_frames), double(live.bus_errors),
                          double(live.tx_dropped), double(requests_), double(negatives_)};
      w.did(*spec, v);
      return true;
    }
    default: return false;
  }
}

std::uint8_t UdsServer::read_did(std::span<const std::uint8_t> rq, const LiveValues& live, Writer& w) const noexcept {
  if (rq.size() < 3 || (rq.size() - 1) % 2 != 0 || (rq.size() - 1) / 2 > uds::kMaxDidsPerRequest)
    return uds::nrc::incorrect_length;
  bool any = false;
  // DIDs this server does not have are left out; none at all is out of range.
  for (std::size_t i = 1; i + 1 < rq.size(); i += 2)
    any |= write_did(static_cast<std::uint16_t>(rq[i] << 8 | rq[i + 1]), live, w);
  return any ? 0 : uds::nrc::request_out_of_range;
}

std::uint8_t UdsServer::read_dtc(std::span<const std::uint8_t> rq, const FaultImage& faults, Writer& w) const noexcept {
  namespace report = uds::dtc_report;
  if (rq.size() < 2) return uds::nrc::incorrect_length;
  const std::uint8_t sub = rq[1];
  const auto code_of = [](std::size_t i) { return proto::dtc_at(i).code; };
  switch (sub) {
    case report::number_by_status_mask:
    case report::by_status_mask:
    case report::supported: {
      if (rq.size() != (sub == report::supported ? 2u : 3u)) return uds::nrc::incorrect_length;
      const std::uint8_t mask = sub == report::supported ? 0xFF : rq[2];
      w.put(sub);
      w.put(uds::kStatusAvailabilityMask);
      std::size_t count = 0;
      if (sub == report::number_by_status_mask) {
        for (const auto& r : faults.records) count += (r.status & mask) != 0;
        w.put(uds::kDtcFormatIso14229);
        w.put_be(count, 2);
        return 0;
      }
      for (std::size_t i = 0; i < faults.records.size(); ++i) {
        if (sub == report::by_status_mask && !(faults.records[i].status & mask)) continue;
        w.put_be(code_of(i), 3);
        w.put(faults.records[i].status);
      }
      return 0;
    }
    case report::snapshot_by_dtc:
    case report::extended_data_by_dtc: {
      if (rq.size() != 6) return uds::nrc::incorrect_length;
      const auto index = proto::dtc_index_of(be24(rq.subspan(2, 3)));
      const std::uint8_t record = rq[5];
      if (!index) return uds::nrc::request_out_of_range;
      const auto& r = faults.records[*index];
      w.put(sub);
      w.put_be(code_of(*index), 3);
      w.put(r.status);
      if (sub == report::snapshot_by_dtc) {
        if (record != uds::kSnapshotRecord && record != 0xFF) return uds::nrc::request_out_of_range;
        if (r.occurrences == 0) return 0;  // no snapshot taken: the DTC and its status only
        w.put(uds::kSnapshotRecord);
        w.put(2);  // identifiers in the record
        w.did(*uds::find_did(uds::did::train_state), train_state_values(r.snapshot));
        w.did(*uds::find_did(uds::did::bogie_pressures), bogie_pressure_values(r.snapshot));
        return 0;
      }
      namespace er = uds::extended_record;
      if (record != er::all && (record < er::occurrences || record > er::cycles_since_failure))
        return uds::nrc::request_out_of_range;
      if (record == er::all || record == er::occurrences) {
        w.put(er::occurrences);
        w.put_be(r.occurrences, 4);
      }
      if (record == er::all || record == er::first_last_wall) {
        w.put(er::first_last_wall);
        w.put_be(static_cast<std::uint32_t>(std::min(wall_seconds(r.first), 4294967295.0)), 4);
        w.put_be(static_cast<std::uint32_t>(std::min(wall_seconds(r.last), 4294967295.0)), 4);
      }
      if (record == er::all || record == er::cycles_since_failure) {
        w.put(er::cycles_since_failure);
        w.put_be(r.cycles_since_failure, 2);
      }
      return 0;
    }
    default: return uds::nrc::sub_function_not_supported;
  }
}

std::uint8_t UdsServer::security_access(const UdsRequest& request, Writer& w) noexcept {
  const auto rq = request.bytes;
  if (session_ == Session::default_session) return uds::nrc::service_not_in_session;
  if (rq.size() < 2) return uds::nrc::incorrect_length;
  const std::uint8_t sub = rq[1];
  if (sub != uds::kRequestSeed && sub != uds::kSendKey) return uds::nrc::sub_function_not_supported;
  if (rq.size() != (sub == uds::kRequestSeed ? 2 : 2 + uds::kKeyBytes)) return uds::nrc::incorrect_length;
  if (secret_.empty()) return uds::nrc::conditions_not_correct;
  w.put(sub);
  if (sub == uds::kRequestSeed) {
    if (request.now_s < locked_out_until_s_) return uds::nrc::time_delay_not_expired;
    if (unlocked_) {  // already unlocked: a seed of zeros (ISO 14229-1 9.4.1)
      for (std::size_t i = 0; i < uds::kSeedBytes; ++i) w.put(0);
      return 0;
    }
    auto seed = request.entropy;
    if (std::all_of(seed.begin(), seed.end(), [](std::uint8_t b) { return b == 0; })) seed[0] = 1;
    seed_ = seed;
    for (const auto b : seed) w.put(b);
    return 0;
  }
  if (!seed_) return uds::nrc::request_sequence_error;
  const auto expected = uds::security_key(secret_, *seed_);
  seed_.reset();  // a seed answers one key
  if (!expected) return uds::nrc::conditions_not_correct;
  // Compared in constant time: the time of a wrong answer tells nothing.
  std::uint8_t difference = 0;
  for (std::size_t i = 0; i < uds::kKeyBytes; ++i) difference |= static_cast<std::uint8_t>((*expected)[i] ^ rq[2 + i]);
  if (difference == 0) {
    unlocked_ = true;
    ++unlocks_;
    failed_keys_ = 0;
    return 0;
  }
  if (++failed_keys_ >= uds::kMaxKeyAttempts) {
    failed_keys_ = 0;
    ++lockouts_;
    locked_out_until_s_ = request.now_s + uds::kLockoutS;
    return uds::nrc::exceeded_attempts;
  }
  return uds::nrc::invalid_key;
}

std::uint8_t UdsServer::clear_dtc(std::span<const std::uint8_t> rq, UdsAnswer& answer, Writer&) const noexcept {
  if (session_ == Session::default_session) return uds::nrc::service_not_in_session;
  if (!unlocked_) return uds::nrc::security_access_denied;
  if (rq.size() != 4) return uds::nrc::incorrect_length;
  const std::uint32_t group = be24(rq.subspan(1, 3));
  if (group == uds::kAllDtcs) {
    answer.clear = ClearRequest{};
    return 0;
  }
  const auto index = proto::dtc_index_of(group);
  if (!index) return uds::nrc::request_out_of_range;
  answer.clear = ClearRequest{*index};
  return 0;
}

}  // namespace brake::diagnostics
