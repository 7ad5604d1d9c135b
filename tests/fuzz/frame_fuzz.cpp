// libFuzzer: any bytes as a stream of frames into the gateway's input image
// (unpack, E2E counter check, staleness) and one control period.
// Input: repeated [id_lo id_hi len data*8 dt]; the gateway must neither crash
// nor put a non-finite or out-of-limit value into its outputs.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "brake/gateway/gateway.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto config = brake::control::paper_test_train();
  brake::gateway::Gateway gateway(config, {});
  double now = 0;
  constexpr std::size_t kRecord = 12;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    const std::uint8_t* r = data + at;
    brake::proto::Frame frame;
    frame.id = (static_cast<std::uint32_t>(r[0]) | static_cast<std::uint32_t>(r[1]) << 8) & 0x7FF;
    frame.len = static_cast<std::uint8_t>(r[2] % 9);
    for (std::size_t i = 0; i < 8; ++i) frame.data[i] = r[3 + i];
    now += r[11] * 1e-3;
    gateway.receive(frame, now);
    if (r[11] & 0x80) {
      for (const auto& out : gateway.step(now)) {
        if (out.len != 8) std::abort();
      }
      const auto& o = gateway.outputs();
      for (double p : o.target_pressure_pa)
        if (!std::isfinite(p) || p < 0 || p > config.train.max_cylinder_pressure_pa) std::abort();
      for (double f : o.ed_request_n)
        if (!std::isfinite(f) || f < 0) std::abort();
      // Supervision's findings go on the bus too.
      if (!std::isfinite(o.status.decel_error_mps2) || !std::isfinite(o.status.load_ratio) || o.status.load_ratio < 0)
        std::abort();
    }
  }
  return 0;
}
