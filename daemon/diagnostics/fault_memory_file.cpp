#include "brake/diagnostics/fault_memory_file.hpp"

#include <bit>
#include <boost/crc.hpp>
#include <cstring>

namespace brake::diagnostics {

namespace {

constexpr std::array<std::uint8_t, 4> kMagic{'B', 'G', 'F', 'M'};

class Writer {
 public:
  explicit Writer(FaultFileBuffer& out) : out_(out) {}
  template <typename T>
  void put(T value) noexcept {
    using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::conditional_t<sizeof(T) == 4, std::uint32_t,
                                 std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
    const auto bits = std::bit_cast<U>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) out_[n_++] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
  std::size_t size() const noexcept { return n_; }

 private:
  FaultFileBuffer& out_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  template <typename T>
  T get() noexcept {
    using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::conditional_t<sizeof(T) == 4, std::uint32_t,
                                 std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
    U bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) bits |= static_cast<U>(static_cast<U>(in_[n_++]) << (8 * i));
    return std::bit_cast<T>(bits);
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t n_ = 0;
};

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace

std::size_t encode_fault_file(const FaultImage& image, FaultFileBuffer& out) noexcept {
  Writer w(out);
  for (auto c : kMagic) w.put(c);
  w.put(kFaultFileVersion);
  w.put(static_cast<std::uint16_t>(kFaultRecordBytes));
  w.put(image.operation_cycle);
  w.put(image.sequence);
  w.put(static_cast<std::uint16_t>(image.records.size()));
  for (std::size_t i = 0; i < image.records.size(); ++i) {
    const auto& r = image.records[i];
    w.put(proto::dtc_at(i).code);
    w.put(r.status);
    w.put(r.occurrences);
    w.put(r.cycles_since_failure);
    for (const auto& o : {r.first, r.last}) {
      w.put(o.monotonic_s);
      w.put(o.wall_s);
    }
    const auto& s = r.snapshot;
    w.put(s.speed_mps);
    w.put(s.target_decel_mps2);
    w.put(s.measured_decel_mps2);
    w.put(s.beta_hat);
    w.put(s.mode);
    w.put(s.bogie_count);
    for (std::size_t b = 0; b < proto::kMaxBogies; ++b) {
      w.put(s.target_pressure_pa[b]);
      w.put(s.measured_pressure_pa[b]);
    }
  }
  const auto n = w.size();
  w.put(crc32(std::span(out.data(), n)));
  return w.size();
}

FaultFileRead decode_fault_file(std::span<const std::uint8_t> bytes) {
  FaultFileRead result;
  auto refuse = [&](std::string why) {
    result.image = FaultImage{};
    result.error = std::move(why);
    return result;
  };
  if (bytes.size() < kFaultHeaderBytes + 4)
    return refuse("shorter than its header (" + std::to_string(bytes.size()) + " bytes)");
  if (!std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) return refuse("not a fault memory file");
  Reader r(bytes.subspan(kMagic.size()));
  const auto version = r.get<std::uint16_t>();
  if (version > kFaultFileVersion)
    return refuse("written by a newer gateway (file version " + std::to_string(version) + ", this one reads " +
                  std::to_string(kFaultFileVersion) + ")");
  if (version != kFaultFileVersion) return refuse("unknown file version " + std::to_string(version));
  if (r.get<std::uint16_t>() != kFaultRecordBytes) return refuse("record size does not match version 1");
  result.image.operation_cycle = r.get<std::uint32_t>();
  result.image.sequence = r.get<std::uint64_t>();
  const auto count = r.get<std::uint16_t>();
  const std::size_t expected = kFaultHeaderBytes + count * kFaultRecordBytes + 4;
  if (bytes.size() != expected)
    return refuse("truncated or padded: " + std::to_string(bytes.size()) + " bytes, " + std::to_string(count) +
                  " records make " + std::to_string(expected));
  Reader crc_reader(bytes.subspan(bytes.size() - 4));
  if (crc_reader.get<std::uint32_t>() != crc32(bytes.first(bytes.size() - 4)))
    return refuse("checksum mismatch (torn or corrupt)");
  for (std::size_t k = 0; k < count; ++k) {
    const auto code = r.get<std::uint32_t>();
    DtcRecord rec;
    rec.status = r.get<std::uint8_t>();
    rec.occurrences = r.get<std::uint32_t>();
    rec.cycles_since_failure = r.get<std::uint16_t>();
    for (auto* o : {&rec.first, &rec.last}) {
      o->monotonic_s = r.get<double>();
      o->wall_s = r.get<double>();
    }
    auto& s = rec.snapshot;
    s.speed_mps = r.get<double>();
    s.target_decel_mps2 = r.get<double>();
    s.measured_decel_mps2 = r.get<double>();
    s.beta_hat = r.get<double>();
    s.mode = r.get<std::uint8_t>();
    s.bogie_count = r.get<std::uint8_t>();
    for (std::size_t b = 0; b < proto::kMaxBogies; ++b) {
      s.target_pressure_pa[b] = r.get<double>();
      s.measured_pressure_pa[b] = r.get<double>();
    }
    if (const auto index = proto::dtc_index_of(code)) result.image.records[*index] = rec;
    else ++result.skipped;
  }
  return result;
}

}  // namespace brake::diagnostics
