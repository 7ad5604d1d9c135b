#include "uds_tester.hpp"

#include <cstdio>
#include <iostream>
#include <optional>
#include <system_error>

#include "brake/config/gateway_config.hpp"
#include "brake/diagnostics/uds_server.hpp"
#include "brake/proto/dtc.hpp"
#include "brake/proto/uds.hpp"
#include "brake/socketcan/isotp_socket.hpp"
#include "fault_report.hpp"

namespace brakectl {
namespace {

namespace bd = brake::diagnostics;
namespace bp = brake::proto;
namespace uds = brake::proto::uds;
using Bytes = std::vector<std::uint8_t>;

std::string hex(const Bytes& bytes) {
  std::string out;
  char b[4];
  for (const auto v : bytes) {
    std::snprintf(b, sizeof b, "%s%02X", out.empty() ? "" : " ", v);
    out += b;
  }
  return out;
}

std::uint32_t be(const Bytes& b, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v = v << 8 | b[at + i];
  return v;
}

class Tester {
 public:
  explicit Tester(const UdsTarget& t)
      : socket_(t.interface, t.response_id, t.request_id,
                t.padding < 0 ? std::nullopt : std::optional<std::uint8_t>(static_cast<std::uint8_t>(t.padding))),
        timeout_ms_(t.timeout_ms) {}

  // Whatever answers `request`, negative responses included (response
  // pending is waited out); nullopt after saying on stderr why there is none.
  std::optional<Bytes> exchange(const Bytes& request) {
    if (const int err = socket_.send(request); err < 0) {
      std::cerr << "brakectl: sending to " << socket_.interface() << ": " << std::generic_category().message(-err) << "\n";
      return std::nullopt;
    }
    Bytes response(brake::socketcan::IsoTpSocket::kMaxMessage);
    for (int wait_ms = timeout_ms_;;) {
      if (!socket_.wait(std::chrono::milliseconds(wait_ms))) {
        std::cerr << "brakectl: no answer to " << hex(request) << " within " << wait_ms << " ms\n";
        return std::nullopt;
      }
      const long n = socket_.receive(response);
      if (n < 0) {
        std::cerr << "brakectl: receiving: " << std::generic_category().message(static_cast<int>(-n)) << "\n";
        return std::nullopt;
      }
      response.resize(static_cast<std::size_t>(n));
      if (n >= 3 && response[0] == uds::sid::negative && response[2] == 0x78) {  // response pending: wait P2*
        wait_ms = uds::kP2StarMs;
        response.resize(brake::socketcan::IsoTpSocket::kMaxMessage);
        continue;
      }
      return response;
    }
  }

  // The positive response to `request`; nullopt after saying on stderr why there is none.
  std::optional<Bytes> ask(const Bytes& request) {
    auto answer = exchange(request);
    if (!answer) return std::nullopt;
    const auto& response = *answer;
    if (response.size() >= 3 && response[0] == uds::sid::negative) {
      std::cerr << "brakectl: negative response to " << hex(request) << ": " << uds::nrc_name(response[2]) << " (0x"
                << hex({response[2]}) << ")\n";
      return std::nullopt;
    }
    if (response.empty() || response[0] != request[0] + uds::sid::positive_offset) {
      std::cerr << "brakectl: unexpected answer to " << hex(request) << ": " << hex(response) << "\n";
      return std::nullopt;
    }
    return answer;
  }

 private:
  brake::socketcan::IsoTpSocket socket_;
  int timeout_ms_;
};

// The tester, or nullopt after saying why it cannot be opened.
std::optional<Tester> open(const UdsTarget& t) {
  try {
    return std::optional<Tester>(std::in_place, t);
  } catch (const std::system_error& e) {
    std::cerr << "brakectl: " << e.what() << "\n";
    return std::nullopt;
  }
}

// A hex number of at most `max` ("0x0200", "F1", "7e"); nullopt for anything else.
std::optional<unsigned long> hex_number(const std::string& text, unsigned long max) {
  try {
    std::size_t used = 0;
    const auto v = std::stoul(text, &used, 16);
    if (used == text.size() && v <= max) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::optional<std::uint16_t> did_of(const std::string& text) {
  if (const auto* d = uds::find_did(text)) return d->id;
  if (const auto v = hex_number(text, 0xFFFF)) return static_cast<std::uint16_t>(*v);
  return std::nullopt;
}

std::optional<std::uint32_t> dtc_of(const std::string& text) {
  for (std::size_t i = 0; i < bp::kDtcCount; ++i)
    if (bp::dtc_text(bp::dtc_at(i).code) == text) return bp::dtc_at(i).code;
  return std::nullopt;
}

}  // namespace

int uds_session(const UdsTarget& target, const std::string& session) {
  auto t = open(target);
  if (!t) return 1;
  const std::uint8_t sub = session == "extended" ? 0x03 : 0x01;
  const auto r = t->ask({uds::sid::session_control, sub});
  if (!r || r->size() < 6) return 1;
  std::printf("session %s: P2 %u ms, P2* %u ms\n", session.c_str(), be(*r, 2, 2), be(*r, 4, 2) * 10);
  return 0;
}

int uds_read(const UdsTarget& target, const std::vector<std::string>& names) {
  std::vector<std::uint16_t> ids;
  for (const auto& n : names) {
    const auto id = did_of(n);
    if (!id) {
      std::cerr << "brakectl: " << n << ": not a DID name or hex number (brakectl uds read --help lists them)\n";
      return 1;
    }
    ids.push_back(*id);
  }
  if (ids.empty())
    for (const auto& d : uds::kDids) ids.push_back(d.id);
  auto t = open(target);
  if (!t) return 1;
  int status = 0;
  for (const auto id : ids) {  // one at a time: the text DID has no length of its own
    const auto r = t->ask({uds::sid::read_did, static_cast<std::uint8_t>(id >> 8), static_cast<std::uint8_t>(id)});
    if (!r || r->size() < 3 || be(*r, 1, 2) != id) {
      status = 1;
      continue;
    }
    const Bytes value(r->begin() + 3, r->end());
    if (const auto* spec = uds::find_did(id))
      std::printf("0x%04X %s: %s\n", id, std::string(spec->name).c_str(), uds::format_did(*spec, value).c_str());
    else std::printf("0x%04X: %s\n", id, hex(value).c_str());
  }
  return status;
}

int uds_dtc(const UdsTarget& target, std::uint8_t mask, bool json) {
  auto t = open(target);
  if (!t) return 1;
  const auto list = t->ask({uds::sid::read_dtc, uds::dtc_report::by_status_mask, mask});
  if (!list) return 1;
  std::size_t shown = 0;
  for (std::size_t at = 3; at + 4 <= list->size(); at += 4) {
    const std::uint32_t code = be(*list, at, 3);
    const auto index = bp::dtc_index_of(code);
    if (!index) continue;  // a code this brakectl does not know
    bd::DtcRecord r;
    r.status = (*list)[at + 3];
    const std::uint8_t c[] = {static_cast<std::uint8_t>(code >> 16), static_cast<std::uint8_t>(code >> 8),
                              static_cast<std::uint8_t>(code)};
    const auto ext = t->ask({uds::sid::read_dtc, uds::dtc_report::extended_data_by_dtc, c[0], c[1], c[2],
                             uds::extended_record::all});
    // 59 06 DTC(3) status, then 01 u32, 02 u32 u32, 03 u16.
    if (!ext || ext->size() < 6 + 5 + 9 + 3) return 1;
    r.occurrences = be(*ext, 7, 4);
    r.first.wall_s = be(*ext, 12, 4);
    r.last.wall_s = be(*ext, 16, 4);
    r.cycles_since_failure = static_cast<std::uint16_t>(be(*ext, 21, 2));
    const auto snap = t->ask({uds::sid::read_dtc, uds::dtc_report::snapshot_by_dtc, c[0], c[1], c[2], uds::kSnapshotRecord});
    if (!snap) return 1;
    // 59 04 DTC(3) status, then record 01, 2 identifiers, each DID(2) and its value.
    const auto* state = uds::find_did(uds::did::train_state);
    const auto* pressures = uds::find_did(uds::did::bogie_pressures);
    const std::size_t s_at = 8 + 2, p_at = s_at + uds::did_length(*state) + 2;
    if (snap->size() >= p_at + uds::did_length(*pressures)) {
      const auto sv = *uds::decode_did(*state, {snap->data() + s_at, uds::did_length(*state)});
      const auto pv = *uds::decode_did(*pressures, {snap->data() + p_at, uds::did_length(*pressures)});
      r.snapshot = bd::snapshot_of_dids(sv, pv);
    }
    print_record(*index, r, json, false);
    ++shown;
  }
  if (!json) std::printf("%zu DTCs with status & 0x%02X\n", shown, mask);
  return 0;
}

int uds_clear(const UdsTarget& target, const std::string& secret_file, const std::string& dtc) {
  std::uint32_t group = uds::kAllDtcs;
  if (!dtc.empty() && dtc != "all") {
    const auto code = dtc_of(dtc);
    if (!code) {
      std::cerr << "brakectl: " << dtc << ": not a DTC of this gateway (brakectl dtc-table lists them)\n";
      return 1;
    }
    group = *code;
  }
  const auto secret = brake::config::read_secret_file(secret_file);
  if (!secret.problem.empty()) {
    std::cerr << "brakectl: " << secret.problem << "\n";
    return 1;
  }
  auto t = open(target);
  if (!t) return 1;
  if (!t->ask({uds::sid::session_control, static_cast<std::uint8_t>(uds::Session::extended)})) return 1;
  const auto seed = t->ask({uds::sid::security_access, uds::kRequestSeed});
  if (!seed || seed->size() != 2 + uds::kSeedBytes) return 1;
  std::array<std::uint8_t, uds::kSeedBytes> s{};
  std::copy(seed->begin() + 2, seed->end(), s.begin());
  const auto key = uds::security_key(secret.bytes, s);
  if (!key) return 1;
  Bytes send_key{uds::sid::security_access, uds::kSendKey};
  send_key.insert(send_key.end(), key->begin(), key->end());
  if (!t->ask(send_key)) return 1;
  const bool cleared = t->ask({uds::sid::clear_dtc, static_cast<std::uint8_t>(group >> 16),
                               static_cast<std::uint8_t>(group >> 8), static_cast<std::uint8_t>(group)})
                           .has_value();
  t->ask({uds::sid::session_control, static_cast<std::uint8_t>(uds::Session::default_session)});
  if (!cleared) return 1;
  std::printf("cleared: %s\n", group == uds::kAllDtcs ? "every DTC" : dtc.c_str());
  return 0;
}

int uds_send(const UdsTarget& target, const std::vector<std::string>& text) {
  Bytes request;
  for (const auto& b : text) {
    const auto v = hex_number(b, 0xFF);
    if (!v) {
      std::cerr << "brakectl: " << b << ": not a hex byte\n";
      return 1;
    }
    request.push_back(static_cast<std::uint8_t>(*v));
  }
  if (request.empty()) return 1;
  auto t = open(target);
  if (!t) return 1;
  const auto r = t->exchange(request);
  if (!r) return 1;
  std::printf("%s\n", hex(*r).c_str());
  return r->empty() || (*r)[0] == uds::sid::negative;
}

}  // namespace brakectl
