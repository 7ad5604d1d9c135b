#include "brake/proto/candump.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <charconv>
#include <vector>

namespace brake::proto {
namespace {

constexpr std::uint32_t kErrorFlag = 0x20000000;

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const std::size_t start = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool parse_hex(std::string_view s, std::uint32_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out, 16);
  return ec == std::errc() && p == s.data() + s.size();
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// A 3-digit ID is standard, an 8-digit one extended (candump's own rule).
bool parse_id(std::string_view s, CandumpLine& out, std::string& error) {
  std::uint32_t id = 0;
  if ((s.size() != 3 && s.size() != 8) || !parse_hex(s, id)) {
    error = "bad CAN ID '" + std::string(s) + "' (3 hex digits standard, 8 extended)";
    return false;
  }
  if (s.size() == 3) {
    if (id > kStandardIdMask) {
      error = "standard CAN ID '" + std::string(s) + "' above 7FF";
      return false;
    }
    out.frame.id = id;
    return true;
  }
  out.error_frame = (id & kErrorFlag) != 0;
  out.frame.extended = !out.error_frame;
  out.frame.id = id & kExtendedIdMask;
  return true;
}

bool parse_timestamp(std::string_view s, CandumpLine& out, std::string& error) {
  if (s.size() < 3 || s.front() != '(' || s.back() != ')') {
    error = "bad timestamp '" + std::string(s) + "'";
    return false;
  }
  double t = 0;
  const auto body = s.substr(1, s.size() - 2);
  auto [p, ec] = std::from_chars(body.data(), body.data() + body.size(), t);
  if (ec != std::errc() || p != body.data() + body.size()) {
    error = "bad timestamp '" + std::string(s) + "'";
    return false;
  }
  out.timestamp_s = t;
  return true;
}

std::optional<CandumpLine> parse_screen(std::vector<std::string_view> tokens, CandumpLine line, std::string& error) {
  // iface ID [n] bytes... | iface ID [n] remote request
  if (tokens.size() < 3) {
    error = "expected 'IFACE ID [LEN] DATA...' or 'IFACE ID#DATA'";
    return std::nullopt;
  }
  line.interface = std::string(tokens[0]);
  if (!parse_id(tokens[1], line, error)) return std::nullopt;
  const auto len_token = tokens[2];
  std::uint32_t len = 0;
  if (len_token.size() < 3 || len_token.front() != '[' || len_token.back() != ']' ||
      std::from_chars(len_token.data() + 1, len_token.data() + len_token.size() - 1, len).ec != std::errc() ||
      len > 8) {
    error = "bad length field '" + std::string(len_token) + "' (expected [0]..[8])";
    return std::nullopt;
  }
  line.frame.len = static_cast<std::uint8_t>(len);
  if (tokens.size() >= 5 && tokens[3] == "remote" && tokens[4] == "request") {
    line.remote = true;
    return line;
  }
  if (tokens.size() < 3 + len) {
    error = "length [" + std::to_string(len) + "] but " + std::to_string(tokens.size() - 3) + " data bytes";
    return std::nullopt;
  }
  for (std::size_t i = 0; i < len; ++i) {
    const auto b = tokens[3 + i];
    const int hi = b.size() == 2 ? hex_digit(b[0]) : -1;
    const int lo = b.size() == 2 ? hex_digit(b[1]) : -1;
    if (hi < 0 || lo < 0) {
      error = "bad data byte '" + std::string(b) + "'";
      return std::nullopt;
    }
    line.frame.data[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  // Anything after the bytes is candump -a's ASCII column: ignored.
  return line;
}

}  // namespace

std::optional<CandumpLine> parse_cansend(std::string_view text, std::string& error) {
  CandumpLine line;
  const auto hash = text.find('#');
  if (hash == std::string_view::npos) {
    error = "expected ID#DATA, no '#' in '" + std::string(text) + "'";
    return std::nullopt;
  }
  if (!parse_id(text.substr(0, hash), line, error)) return std::nullopt;
  auto data = text.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {
    error = "CAN FD frames (ID##...) are not supported";
    return std::nullopt;
  }
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    line.remote = true;
    std::uint32_t len = 0;
    if (data.size() > 1 && (!parse_hex(data.substr(1), len) || len > 8)) {
      error = "bad remote request length in '" + std::string(text) + "'";
      return std::nullopt;
    }
    line.frame.len = static_cast<std::uint8_t>(len);
    return line;
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < data.size();) {
    if (data[i] == '.') {
      ++i;
      continue;
    }
    const int hi = hex_digit(data[i]);
    const int lo = i + 1 < data.size() ? hex_digit(data[i + 1]) : -1;
    if (hi < 0 || lo < 0) {
      error = "bad data '" + std::string(data) + "' (hex byte pairs expected)";
      return std::nullopt;
    }
    if (n == 8) {
      error = "more than 8 data bytes in '" + std::string(data) + "'";
      return std::nullopt;
    }
    line.frame.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    i += 2;
  }
  line.frame.len = static_cast<std::uint8_t>(n);
  return line;
}

std::optional<CandumpLine> parse_candump_line(std::string_view text, std::string& error) {
  error.clear();
  auto tokens = split_ws(text);
  if (tokens.empty()) return std::nullopt;
  CandumpLine line;
  if (tokens[0].front() == '(') {
    if (!parse_timestamp(tokens[0], line, error)) return std::nullopt;
    tokens.erase(tokens.begin());
  }
  // Log format: IFACE ID#DATA [flags]
  if (tokens.size() >= 2 && tokens[1].find('#') != std::string_view::npos) {
    auto parsed = parse_cansend(tokens[1], error);
    if (!parsed) return std::nullopt;
    parsed->timestamp_s = line.timestamp_s;
    parsed->interface = std::string(tokens[0]);
    return parsed;
  }
  return parse_screen(std::move(tokens), std::move(line), error);
}

std::string format_candump_log(double time_s, std::string_view interface, const Frame& frame, bool error_frame) {
  const auto seconds = static_cast<long long>(std::floor(time_s));
  const auto micros = std::min(999999LL, static_cast<long long>(std::llround((time_s - static_cast<double>(seconds)) * 1e6)));
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "(%010lld.%06lld) ", seconds, micros);
  std::string out = stamp;
  out += interface;
  out += ' ';
  if (!error_frame) return out + format_cansend(frame);
  char id[16];
  std::snprintf(id, sizeof id, "%08X", 0x20000000u | (frame.id & 0x1FFFFFFFu));  // CAN_ERR_FLAG
  Frame data = frame;
  data.extended = true;
  const auto text = format_cansend(data);
  return out + id + text.substr(text.find('#'));
}

std::string format_cansend(const Frame& frame) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  const unsigned digits = frame.extended ? 8 : 3;
  for (unsigned i = digits; i-- > 0;) out += kHex[(frame.id >> (4 * i)) & 0xF];
  out += '#';
  for (std::size_t i = 0; i < frame.len && i < 8; ++i) {
    out += kHex[frame.data[i] >> 4];
    out += kHex[frame.data[i] & 0xF];
  }
  return out;
}

}  // namespace brake::proto
