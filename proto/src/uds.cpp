#include "brake/proto/uds.hpp"

#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace brake::proto::uds {
namespace {

struct NrcName {
  std::uint8_t code;
  const char* name;
};
constexpr NrcName kNrcNames[] = {
    {0x10, "generalReject"},
    {nrc::service_not_supported, "serviceNotSupported"},
    {nrc::sub_function_not_supported, "subFunctionNotSupported"},
    {nrc::incorrect_length, "incorrectMessageLengthOrInvalidFormat"},
    {nrc::response_too_long, "responseTooLong"},
    {nrc::conditions_not_correct, "conditionsNotCorrect"},
    {nrc::request_sequence_error, "requestSequenceError"},
    {nrc::request_out_of_range, "requestOutOfRange"},
    {nrc::security_access_denied, "securityAccessDenied"},
    {nrc::invalid_key, "invalidKey"},
    {nrc::exceeded_attempts, "exceededNumberOfAttempts"},
    {nrc::time_delay_not_expired, "requiredTimeDelayNotExpired"},
    {0x78, "requestCorrectlyReceivedResponsePending"},
    {0x7E, "subFunctionNotSupportedInActiveSession"},
    {nrc::service_not_in_session, "serviceNotSupportedInActiveSession"}};

double raw_limit(const Field& f, bool high) {
  const double span = std::ldexp(1.0, 8 * f.bytes);
  if (f.is_signed) return high ? span / 2 - 1 : -span / 2;
  return high ? span - 1 : 0;
}

}  // namespace

std::string nrc_name(std::uint8_t code) {
  for (const auto& n : kNrcNames)
    if (n.code == code) return n.name;
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", code);
  return hex;
}

std::optional<std::array<std::uint8_t, kKeyBytes>> security_key(std::span<const std::uint8_t> secret,
                                                                std::span<const std::uint8_t, kSeedBytes> seed) {
  std::array<std::uint8_t, EVP_MAX_MD_SIZE> mac{};
  unsigned length = 0;
  if (!HMAC(EVP_sha256(), secret.data(), static_cast<int>(secret.size()), seed.data(), seed.size(), mac.data(), &length)
      || length < kKeyBytes)
    return std::nullopt;
  std::array<std::uint8_t, kKeyBytes> key{};
  std::copy_n(mac.begin(), kKeyBytes, key.begin());
  return key;
}

const DidSpec* find_did(std::uint16_t id) noexcept {
  for (const auto& d : kDids)
    if (d.id == id) return &d;
  return nullptr;
}

const DidSpec* find_did(std::string_view name) noexcept {
  for (const auto& d : kDids)
    if (d.name == name) return &d;
  return nullptr;
}

std::size_t did_length(const DidSpec& spec) noexcept {
  std::size_t n = 0;
  for (const auto& f : spec.fields) n += std::size_t{f.bytes} * f.count;
  return n;
}

std::size_t did_value_count(const DidSpec& spec) noexcept {
  std::size_t n = 0;
  for (const auto& f : spec.fields) n += f.count;
  return n;
}

void encode_did(const DidSpec& spec, std::span<const double> values, std::span<std::uint8_t> out) noexcept {
  std::size_t v = 0, at = 0;
  for (const auto& f : spec.fields) {
    for (std::size_t i = 0; i < f.count; ++i, ++v) {
      const double value = v < values.size() && std::isfinite(values[v]) ? values[v] : 0.0;
      const double raw = std::clamp(std::round(value / f.scale), raw_limit(f, false), raw_limit(f, true));
      const auto bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(raw));
      for (std::size_t b = 0; b < f.bytes && at < out.size(); ++b)
        out[at++] = static_cast<std::uint8_t>(bits >> (8 * (f.bytes - 1 - b)));
    }
  }
}

std::optional<std::vector<double>> decode_did(const DidSpec& spec, std::span<const std::uint8_t> bytes) {
  if (bytes.size() != did_length(spec)) return std::nullopt;
  std::vector<double> values;
  std::size_t at = 0;
  for (const auto& f : spec.fields) {
    for (std::size_t i = 0; i < f.count; ++i) {
      std::uint64_t bits = 0;
      for (std::size_t b = 0; b < f.bytes; ++b) bits = bits << 8 | bytes[at++];
      double raw = static_cast<double>(bits);
      if (f.is_signed && bits >> (8 * f.bytes - 1)) raw -= std::ldexp(1.0, 8 * f.bytes);
      values.push_back(raw * f.scale);
    }
  }
  return values;
}

std::string format_did(const DidSpec& spec, std::span<const std::uint8_t> bytes) {
  if (spec.fields.empty()) return std::string(bytes.begin(), bytes.end());
  const auto values = decode_did(spec, bytes);
  if (!values) return "(" + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(did_length(spec)) + ")";
  std::string out;
  std::size_t v = 0;
  // Repeated fields show only as many values as the DID's first field (a count) says.
  const std::size_t shown = spec.fields.size() > 1 && spec.fields[1].count > 1 ? static_cast<std::size_t>((*values)[0]) : 0;
  for (const auto& f : spec.fields) {
    for (std::size_t i = 0; i < f.count; ++i, ++v) {
      if (f.count > 1 && i >= shown) continue;
      std::string name(f.name);
      if (f.count > 1) name += "[" + std::to_string(i + 1) + "]";
      const double step = f.scale * f.display_factor;
      const int precision = step >= 1 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
      char text[96];
      std::snprintf(text, sizeof text, "%s %.*f%s%s", name.c_str(), precision, (*values)[v] * f.display_factor,
                    f.display_unit.empty() ? "" : " ", std::string(f.display_unit).c_str());
      if (!out.empty()) out += ", ";
      out += text;
    }
  }
  return out;
}

std::string did_table() {
  std::string out;
  for (const auto& d : kDids) {
    char line[64];
    const std::string length = d.fields.empty() ? "text" : std::to_string(did_length(d)) + " bytes";
    std::snprintf(line, sizeof line, "0x%04X  %-20s %-9s  ", d.id, std::string(d.name).c_str(), length.c_str());
    out += line;
    out += d.meaning;
    out += '\n';
  }
  return out;
}

}  // namespace brake::proto::uds
