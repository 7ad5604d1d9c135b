// libFuzzer: any bytes as a sequence of UDS requests into one server, with a
// fault memory holding stored DTCs. Input: repeated [control len byte*len]:
// control's low 7 bits advance the clock (x 100 ms); its high bit replaces the
// request by the right SendKey for the last seed, so that the unlocked
// services are reached too. The server must never crash, never write beyond
// its response, and answer each request with its positive response or a
// three-byte negative one for that service.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "brake/diagnostics/uds_server.hpp"

namespace bd = brake::diagnostics;
namespace uds = brake::proto::uds;

namespace {

bd::FaultImage stored_faults() {
  bd::FaultMemory memory;
  memory.begin_cycle({});
  bd::ActiveDtcs active;
  for (std::size_t i = 0; i < active.size(); i += 3) active[i] = true;
  bd::Snapshot s;
  s.bogie_count = 4;
  memory.update(active, s, {1.0, 1.7e9});
  return memory.image();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::uint8_t> secret(24, 0x5A);
  static const bd::FaultImage faults = stored_faults();
  bd::UdsServer server(bd::UdsIdentity{.software_version = "fuzz", .bogies = 4}, secret, 5.0);
  bd::LiveValues live;
  live.train.bogie_count = 200;  // more than any train: the DID must stay in bounds
  std::array<std::uint8_t, bd::UdsServer::kMaxResponse> response{};
  std::array<std::uint8_t, uds::kSeedBytes> seed{};
  double now = 0;
  for (std::size_t at = 0; at + 2 <= size;) {
    const std::uint8_t control = data[at];
    const std::size_t len = std::min<std::size_t>(data[at + 1], size - at - 2);
    std::vector<std::uint8_t> request(data + at + 2, data + at + 2 + len);
    at += 2 + len;
    now += (control & 0x7F) * 0.1;
    if (control & 0x80) {
      const auto key = uds::security_key(secret, seed);
      request = {uds::sid::security_access, uds::kSendKey};
      request.insert(request.end(), key->begin(), key->end());
    }
    bd::UdsRequest rq{request, now, {}};
    rq.entropy.fill(static_cast<std::uint8_t>(at));
    const auto answer = server.handle(rq, live, faults, response);
    if (answer.length > response.size()) std::abort();
    if (answer.length == 0) continue;
    if (request.empty()) std::abort();
    if (response[0] == uds::sid::negative) {
      if (answer.length != 3 || response[1] != request[0]) std::abort();
    } else if (response[0] != static_cast<std::uint8_t>(request[0] + uds::sid::positive_offset)) {
      std::abort();
    }
    if (answer.clear && request[0] != uds::sid::clear_dtc) std::abort();
    if (request.size() == 2 && request[0] == uds::sid::security_access && request[1] == uds::kRequestSeed &&
        answer.length == 2 + uds::kSeedBytes)
      std::copy(response.begin() + 2, response.begin() + 2 + uds::kSeedBytes, seed.begin());
  }
  return 0;
}
