#pragma once
// brakectl uds: a UDS tester for brake-gatewayd over the kernel's ISO-TP.
#include <cstdint>
#include <string>
#include <vector>

namespace brakectl {

struct UdsTarget {
  std::string interface;
  std::uint32_t request_id = 0x7E0, response_id = 0x7E8;
  int timeout_ms = 1000;  // P2 is 50 ms; an answer later than this is none
  int padding = 0xCC;     // requests padded to 8 bytes with this byte; -1: not padded
};

// Each returns 0, or 1 with the reason on stderr (no answer, a negative
// response, a socket that cannot be opened).
int uds_session(const UdsTarget& target, const std::string& session);
// Every DID when `dids` is empty; names or hex numbers (0x0200).
int uds_read(const UdsTarget& target, const std::vector<std::string>& dids);
// The DTCs whose status matches `mask`, with occurrences, times and snapshot.
int uds_dtc(const UdsTarget& target, std::uint8_t mask, bool json);
// Unlocks with the secret and clears `dtc` ("U1100-87"), or every DTC when empty.
int uds_clear(const UdsTarget& target, const std::string& secret_file, const std::string& dtc);
// A raw request in hex ("22 F1 95"); prints the raw response in hex, a
// negative one too (and returns 1 for it).
int uds_send(const UdsTarget& target, const std::vector<std::string>& bytes);

}  // namespace brakectl
