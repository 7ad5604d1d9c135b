// libFuzzer: brakectl decode's line parsers on any text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "brake/proto/candump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  if (const auto line = brake::proto::parse_candump_line(text, error)) {
    if (line->frame.len > 8) std::abort();
    // What we parse, we can print back and parse again to the same frame.
    std::string again_error;
    const auto again = brake::proto::parse_cansend(brake::proto::format_cansend(line->frame), again_error);
    if (!line->remote && !line->error_frame && (!again || !(again->frame == line->frame))) std::abort();
  }
  error.clear();
  if (const auto frame = brake::proto::parse_cansend(text, error))
    if (frame->frame.len > 8) std::abort();
  return 0;
}
