#pragma once
// The text formats of can-utils: candump's screen format, its log format
// (-L / -l) and cansend's frame syntax.
#include <optional>
#include <string>
#include <string_view>

#include "brake/proto/frame.hpp"

namespace brake::proto {

struct CandumpLine {
  std::optional<double> timestamp_s;
  std::string interface;
  Frame frame;
  bool remote = false;       // RTR: no data
  bool error_frame = false;  // CAN_ERR_FLAG set; frame.id holds the error class bits
};

// Parses one line of `candump` (screen or log format). Blank lines give
// nullopt with an empty error; a malformed line gives nullopt and says why.
std::optional<CandumpLine> parse_candump_line(std::string_view line, std::string& error);

// "123#0011223344556677" / "12345678#..." (cansend and candump -L syntax, upper-case hex).
std::string format_cansend(const Frame& frame);
// One line of `candump -L`: "(1702670000.123456) can0 123#0011". An error
// frame carries its class bits in frame.id and is written with CAN_ERR_FLAG.
std::string format_candump_log(double time_s, std::string_view interface, const Frame& frame, bool error_frame);
// Parses cansend syntax ("123#DEADBEEF", "1234ABCD#", "123#R"); nullopt and error when malformed.
std::optional<CandumpLine> parse_cansend(std::string_view text, std::string& error);

}  // namespace brake::proto
