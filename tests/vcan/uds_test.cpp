// UDS over the kernel's ISO-TP against a running brake-gatewayd on vcan (run
// through tests/vm/run-in-vm, whose kernel has can-isotp): raw requests from
// can-utils' isotpsend/isotprecv, an independent ISO-TP tester, answered byte
// for byte; brakectl uds reading, listing and clearing DTCs; and a flood of
// requests during a stop that changes neither the loop's period nor the brake.
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "brake/socketcan/isotp_socket.hpp"
#include "system_fixture.hpp"

using namespace brake::test;
using namespace std::chrono_literals;

namespace {

// Without the trailing newlines and spaces that shell tools print.
std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string capture(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buffer[4096];
  while (const auto n = std::fread(buffer, 1, sizeof buffer, p)) out.append(buffer, n);
  pclose(p);
  return trimmed(out);
}

std::string hex_of(const std::string& text) {
  std::string out;
  char b[4];
  for (const unsigned char c : text) {
    std::snprintf(b, sizeof b, "%s%02X", out.empty() ? "" : " ", c);
    out += b;
  }
  return out;
}

const std::string kSecretFile = tmp("uds-secret");

// The shipped configuration with the test's secret, and an S3 time long
// enough for a test that starts two processes per request under TCG (S3
// itself is a unit test).
std::string uds_config() {
  std::ofstream(kSecretFile) << "test-depot-secret-4f1e2d3c\n";
  run("chmod 600 " + kSecretFile);
  std::ifstream in(kConfig);
  std::stringstream text;
  text << in.rdbuf();
  const auto config = tmp("uds.toml");
  const auto with_secret = std::regex_replace(text.str(), std::regex("secret_file = \"[^\"]*\""),
                                             "secret_file = \"" + kSecretFile + "\"");
  std::ofstream(config) << std::regex_replace(with_secret, std::regex("session_timeout_s = 5"), "session_timeout_s = 60");
  return config;
}

Process uds_gatewayd(const std::string& config, const std::string& name) {
  return Process({BRAKE_GATEWAYD, "--config", config, "--interface", kIface, "--mode", "decel"}, tmp(name));
}

bool wait_log(const Process& p, const std::string& text, std::chrono::milliseconds timeout = 5s) {
  for (auto end = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < end;) {
    if (p.err().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// can-utils' tester: one isotprecv for the whole test (bound once, so no
// response can come before a receiver is there), line-buffered by stdbuf;
// each request goes out through isotpsend and waits for the next line.
class CanUtilsTester {
 public:
  CanUtilsTester()
      : recv_({"stdbuf", "-oL", "isotprecv", "-l", "-s", "7E0", "-d", "7E8", kIface}, tmp("isotprecv")) {
    // Bound once TesterPresent is answered; late answers to the tries are skipped.
    for (int i = 0; i < 50 && request("3E 00", 300ms).empty(); ++i) {
    }
    std::this_thread::sleep_for(500ms);
    const auto out = recv_.out();
    seen_ = out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1;
  }
  ~CanUtilsTester() { recv_.signal(SIGTERM); }
  // The response as isotprecv prints it ("62 F1 95 ..."); empty after `timeout`.
  std::string request(const std::string& request, std::chrono::milliseconds timeout = 5s) {
    run("echo '" + request + "' | isotpsend -s 7E0 -d 7E8 " + kIface);
    for (auto end = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < end;) {
      const auto out = recv_.out();
      if (const auto eol = out.find('\n', seen_); eol != std::string::npos) {
        auto line = trimmed(out.substr(seen_, eol - seen_));
        seen_ = eol + 1;
        return line;
      }
      std::this_thread::sleep_for(20ms);
    }
    return "";
  }

 private:
  Process recv_;
  std::size_t seen_ = 0;
};

class Uds : public System {};

}  // namespace

TEST_F(Uds, RawRequestsFromCanUtilsGetByteExactResponses) {
  const auto config = uds_config();
  auto gw = uds_gatewayd(config, "gatewayd-uds-raw");
  ASSERT_TRUE(wait_log(gw, "UDS on vcan0: requests on 0x7E0, responses on 0x7E8")) << gw.err();
  CanUtilsTester tester;
  const auto isotp = [&](const std::string& request) { return tester.request(request); };

  EXPECT_EQ(isotp("22 F1 95"), "62 F1 95 " + hex_of(BRAKE_VERSION));
  // The configuration's CRC-32 as gzip computes it (its trailer, little-endian).
  const auto crc = capture("gzip -c " + config + " | tail -c 8 | od -An -tx4 -N4 | tr -d ' ' | tr a-f A-F");
  ASSERT_EQ(crc.size(), 8u);
  EXPECT_EQ(isotp("22 01 00"), "62 01 00 " + crc.substr(0, 2) + " " + crc.substr(2, 2) + " " + crc.substr(4, 2) + " " +
                                  crc.substr(6, 2));
  // A multi-frame response (68 bytes): 4 bogies, then 16 targets and 16 measured pressures.
  const auto pressures = isotp("22 02 01");
  EXPECT_EQ(pressures.substr(0, 11), "62 02 01 04") << pressures;
  EXPECT_EQ(pressures.size(), 68u * 3 - 1) << pressures;

  EXPECT_EQ(isotp("22 F1 86"), "62 F1 86 01");
  EXPECT_EQ(isotp("27 01"), "7F 27 7F") << "no SecurityAccess in the default session";
  EXPECT_EQ(isotp("14 FF FF FF"), "7F 14 7F");
  EXPECT_EQ(isotp("31 01 02 03"), "7F 31 11");
  EXPECT_EQ(isotp("22 12 34"), "7F 22 31");
  EXPECT_EQ(isotp("19"), "7F 19 13");
  EXPECT_EQ(isotp("19 05 00"), "7F 19 12");
  // On the bus: a single frame padded to 8 bytes with 0xCC (uds.padding).
  Process dump({"candump", "-L", std::string(kIface) + ",7E8:7FF"}, tmp("candump-uds-padding"));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(isotp("3E 00"), "7E 00");
  std::this_thread::sleep_for(200ms);
  dump.stop();
  EXPECT_NE(dump.out().find(" vcan0 7E8#027E00CCCCCCCCCC"), std::string::npos) << dump.out();
  EXPECT_EQ(isotp("10 03"), "50 03 00 32 01 F4");
  EXPECT_EQ(isotp("22 F1 86"), "62 F1 86 03");
  EXPECT_EQ(isotp("14 FF FF FF"), "7F 14 33") << "locked";
  EXPECT_EQ(isotp("27 02 00 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D 0E 0F"), "7F 27 24") << "no seed asked for";
  const auto seed = isotp("27 01");
  ASSERT_EQ(seed.size(), 18u * 3 - 1) << seed;
  ASSERT_EQ(seed.substr(0, 5), "67 01");
  std::string seed_hex = seed.substr(6);
  seed_hex.erase(std::remove(seed_hex.begin(), seed_hex.end(), ' '), seed_hex.end());
  // The key as Python's hmac computes it from the secret file.
  const auto key = capture("python3 -c 'import sys, hmac, hashlib; s = open(sys.argv[1], \"rb\").read().rstrip(); "
                           "print(\" \".join(\"%02X\" % b for b in hmac.new(s, bytes.fromhex(sys.argv[2]), "
                           "hashlib.sha256).digest()[:16]))' " + kSecretFile + " " + seed_hex);
  ASSERT_EQ(key.size(), 16u * 3 - 1) << key;
  EXPECT_EQ(isotp("27 02 " + key), "67 02");
  EXPECT_EQ(isotp("14 FF FF FF"), "54");
  EXPECT_TRUE(wait_log(gw, "fault memory: every DTC cleared by a UDS tester")) << gw.err();
  EXPECT_EQ(isotp("10 01"), "50 01 00 32 01 F4");
  EXPECT_EQ(isotp("14 FF FF FF"), "7F 14 7F") << "back in the default session";

  EXPECT_EQ(gw.stop(), 0) << gw.err();
  EXPECT_EQ(exit_count(gw.err(), "heap allocations in the running loop:"), 0u) << gw.err();
}

TEST_F(Uds, BrakectlReadsTheLiveValuesListsAStoredDtcAndClearsIt) {
  const auto config = uds_config();
  auto gw = uds_gatewayd(config, "gatewayd-uds-brakectl");
  ASSERT_TRUE(wait_log(gw, "UDS on vcan0")) << gw.err();
  // A fault that comes and goes: the interface down for 0.3 s. The UDS socket outlives it.
  run(std::string("ip link set ") + kIface + " down");
  std::this_thread::sleep_for(300ms);
  run(std::string("ip link set ") + kIface + " up");
  ASSERT_TRUE(wait_log(gw, "is up again")) << gw.err();
  std::this_thread::sleep_for(500ms);

  const std::string uds = std::string(BRAKECTL) + " uds --interface " + kIface;
  const auto values = capture(uds + " read");
  std::cout << values << "\n";
  EXPECT_NE(values.find("0xF195 software_version: " BRAKE_VERSION), std::string::npos) << values;
  EXPECT_NE(values.find("0x0101 train_configuration: cars 2, bogies 4, motor_cars_mask 1"), std::string::npos);
  EXPECT_TRUE(std::regex_search(values, std::regex("0x0200 train_state: speed [0-9.]+ km/h, gateway_mode [0-4], "
                                                    "target_decel [-0-9.]+ m/s\\^2"))) << values;
  EXPECT_TRUE(std::regex_search(values, std::regex("0x0202 counters: fault_flags [0-9]+, periods [1-9][0-9]+")));

  // Failed since the last clear (status bit 5), with its snapshot.
  const auto before = capture(uds + " dtc --mask 0x20");
  std::cout << before << "\n";
  EXPECT_NE(before.find("U1301-00 interface_down (train): 0x"), std::string::npos) << before;
  EXPECT_NE(before.find("at the last onset: "), std::string::npos) << before;
  const auto json = capture(uds + " dtc --json --mask 0x20");
  EXPECT_NE(json.find("\"name\":\"interface_down\""), std::string::npos) << json;

  EXPECT_NE(capture(uds + " clear --secret-file /nonexistent 2>&1").find("/nonexistent"), std::string::npos);
  EXPECT_EQ(capture(uds + " clear --secret-file " + kSecretFile + " U1301-00"), "cleared: U1301-00");
  EXPECT_TRUE(wait_log(gw, "DTC U1301-00 (interface_down) cleared by a UDS tester")) << gw.err();
  const auto after = capture(uds + " dtc --mask 0x20");
  EXPECT_EQ(after.find("interface_down"), std::string::npos) << after;
  EXPECT_NE(after.find("command_stale"), std::string::npos) << "the others are still there\n" << after;

  // A wrong secret is refused, counted, and locks out after three tries.
  const auto wrong = tmp("wrong-secret");
  std::ofstream(wrong) << "not-the-depot-secret-at-all\n";
  run("chmod 600 " + wrong);
  for (int i = 0; i < 2; ++i)
    EXPECT_NE(capture(uds + " clear --secret-file " + wrong + " 2>&1").find("invalidKey (0x35)"), std::string::npos);
  EXPECT_NE(capture(uds + " clear --secret-file " + wrong + " 2>&1").find("exceededNumberOfAttempts (0x36)"),
            std::string::npos);
  EXPECT_NE(capture(uds + " clear --secret-file " + kSecretFile + " 2>&1").find("requiredTimeDelayNotExpired"),
            std::string::npos) << "the right secret must wait too";
  EXPECT_TRUE(wait_log(gw, "3 wrong keys in a row")) << gw.err();
  EXPECT_EQ(gw.stop(), 0) << gw.err();
}

namespace {

struct Stop {
  nlohmann::json can;
  std::uint64_t overruns = 0, late_periods = 0;
  std::size_t status_frames = 0;
  double status_span_s = 0;
  unsigned asked = 0, answered = 0;
};

// A stop from 60 km/h with the gateway's UDS server up, and with or without a
// tester sending requests back to back the whole time: the largest responses
// (a multi-frame DID set, every DTC) and malformed ones.
Stop stop_with(bool flooded, const std::string& name) {
  // GatewayStatus only: the flood's thousands of frames a second would
  // overflow the receive queue of a recorder that shares the one CPU.
  BusRecorder bus({bs::Filter::standard(0x500, 0x7FF)});
  auto gw = uds_gatewayd(uds_config(), "gatewayd-" + name);
  EXPECT_TRUE(wait_log(gw, "UDS on vcan0")) << gw.err();
  auto train = realtime_plant(short_scenario(), "plant-" + name);
  std::atomic<bool> stop{false};
  Stop r;
  std::atomic<unsigned> answered{0}, asked{0};
  std::thread flood([&] {
    if (!flooded) return;
    brake::socketcan::IsoTpSocket tester(kIface, 0x7E8, 0x7E0);
    const std::vector<std::vector<std::uint8_t>> requests{
        {0x22, 0x02, 0x00, 0x02, 0x01, 0x02, 0x02, 0x01, 0x01}, {0x19, 0x0A}, {0x19, 0x02, 0xFF}, {0x22}, {0x99, 1}};
    std::array<std::uint8_t, 4095> response{};
    for (std::size_t i = 0; !stop.load(); ++i) {
      ++asked;
      if (tester.send(requests[i % requests.size()]) == 0 && tester.wait(1000ms) && tester.receive(response) > 0)
        ++answered;
    }
  });
  EXPECT_EQ(train.wait(), 0) << train.err();
  stop = true;
  flood.join();
  EXPECT_EQ(gw.stop(), 0) << gw.err();
  EXPECT_EQ(exit_count(gw.err(), "heap allocations in the running loop:"), 0u) << gw.err();
  r.can = last_json_line(train.out());
  r.overruns = exit_count(gw.err(), "overruns");
  r.late_periods = exit_count(gw.err(), "late periods");
  r.asked = asked;
  r.answered = answered;
  double first = 0, last = 0;
  for (const auto& s : bus.frames()) {
    if (s.frame.id != 0x500) continue;
    if (!r.status_frames++) first = s.time_s;
    last = s.time_s;
  }
  r.status_span_s = last - first;
  std::cout << name << ": " << r.can.dump() << "\n  status frames " << r.status_frames << " in " << r.status_span_s
            << " s; " << gw.err().substr(gw.err().rfind("stopped after")) << "\n";
  return r;
}

}  // namespace

// Against the same stop without a tester, in the same VM (of one CPU, so that
// the host's scheduling hits both runs alike): under TCG the loop runs late
// now and then anyway, and that is not the flood's doing.
TEST_F(Uds, AFloodOfRequestsDuringAStopChangesNeitherThePeriodNorTheBrake) {
  const auto quiet = stop_with(false, "uds-quiet");
  const auto flooded = stop_with(true, "uds-flood");
  std::cout << "UDS requests " << flooded.asked << ", answered " << flooded.answered << "\n";
  EXPECT_GT(flooded.answered, 200u) << "the flood did not flood";
  EXPECT_EQ(flooded.answered, flooded.asked) << "every request was answered";
  // The brake: as without the tester. The average and the distance, not the
  // largest instantaneous error: a few late periods under TCG move that by
  // up to 0.07 in either run (the closed-loop test holds the envelope).
  ASSERT_TRUE(quiet.can["stopped"].get<bool>());
  EXPECT_TRUE(flooded.can["stopped"].get<bool>());
  EXPECT_NEAR(flooded.can["avg_decel_diff"].get<double>(), quiet.can["avg_decel_diff"].get<double>(), 0.02);
  EXPECT_NEAR(flooded.can["stop_distance_m"].get<double>(), quiet.can["stop_distance_m"].get<double>(),
              0.02 * quiet.can["stop_distance_m"].get<double>());
  // The period: a status frame every 10 ms of the stop, and the loop's own
  // counters no worse than without the tester (plus what TCG adds by chance).
  for (const auto* s : {&quiet, &flooded})
    EXPECT_GE(static_cast<double>(s->status_frames), 0.95 * s->status_span_s / 0.010);
  EXPECT_LE(flooded.overruns, 2 * quiet.overruns + 10);
  EXPECT_LE(flooded.late_periods, 2 * quiet.late_periods + 10);
}
