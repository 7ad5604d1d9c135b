// The UDS server byte for byte: every service, every negative response the
// dialect has, the session and security rules, and the wire layout of the DIDs.
#include <gtest/gtest.h>

#include <set>

#include "brake/diagnostics/uds_server.hpp"

namespace bd = brake::diagnostics;
namespace bp = brake::proto;
namespace uds = brake::proto::uds;
using Bytes = std::vector<std::uint8_t>;

namespace {

const Bytes kSecret = [] {
  const std::string s = "depot-secret-0123456789";
  return Bytes(s.begin(), s.end());
}();

bd::UdsIdentity identity() {
  bd::UdsIdentity id;
  id.software_version = "1.2.3";
  id.configuration_crc = 0x3610A686;
  id.cars = 2;
  id.bogies = 4;
  id.motor_cars_mask = 0x1;
  id.control_mode = 1;
  id.period_s = 0.01;
  id.tare_mass_kg = 70000;
  id.aw3_mass_kg = 90000;
  return id;
}

class Uds : public ::testing::Test {
 protected:
  // The response to `rq` at `now_s`, with seed 00 01 .. 0F.
  Bytes ask(const Bytes& rq, double now_s = 1.0) {
    bd::UdsRequest request{rq, now_s, {}};
    for (std::size_t i = 0; i < request.entropy.size(); ++i) request.entropy[i] = static_cast<std::uint8_t>(i);
    last_ = server_.handle(request, live_, faults_, buffer_);
    return Bytes(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(last_.length));
  }
  Bytes nrc(std::uint8_t service, std::uint8_t code) { return {0x7F, service, code}; }
  void unlock(double now_s = 1.0) {
    ASSERT_EQ(ask({0x10, 0x03}, now_s)[0], 0x50);
    const auto seed = ask({0x27, 0x01}, now_s);
    ASSERT_EQ(seed.size(), 18u);
    std::array<std::uint8_t, 16> s{};
    std::copy(seed.begin() + 2, seed.end(), s.begin());
    Bytes key{0x27, 0x02};
    const auto k = uds::security_key(kSecret, s);
    key.insert(key.end(), k->begin(), k->end());
    ASSERT_EQ(ask(key, now_s), (Bytes{0x67, 0x02}));
  }

  bd::UdsServer server_{identity(), kSecret, 5.0};
  bd::LiveValues live_;
  bd::FaultImage faults_;
  std::array<std::uint8_t, bd::UdsServer::kMaxResponse> buffer_{};
  bd::UdsAnswer last_;
};

const std::size_t kCommand = bp::dtc_index(bp::dtc_spec("command_stale"), 0);

}  // namespace

TEST(UdsKey, IsHmacSha256OfTheSeedTruncatedTo16BytesAsPythonComputesIt) {
  // python3: hmac.new(b"depot-secret-0123456789", bytes(range(16)), hashlib.sha256).digest()[:16]
  std::array<std::uint8_t, 16> seed{};
  for (std::size_t i = 0; i < seed.size(); ++i) seed[i] = static_cast<std::uint8_t>(i);
  const auto key = uds::security_key(kSecret, seed);
  ASSERT_TRUE(key);
  const Bytes expected{0xeb, 0x5f, 0xab, 0xf5, 0x73, 0x53, 0xf7, 0xac, 0xe3, 0x04, 0xf2, 0xf7, 0x16, 0x81, 0x57, 0xfb};
  EXPECT_EQ(Bytes(key->begin(), key->end()), expected);
}

TEST(UdsDid, ValuesRoundTripAtTheirResolutionAndSaturateAtTheirRange) {
  const auto& spec = *uds::find_did(uds::did::train_state);
  ASSERT_EQ(uds::did_length(spec), 9u);
  const double v[] = {12.344, 2, -0.8764, 0.9, 1.5};
  std::array<std::uint8_t, 9> bytes{};
  uds::encode_did(spec, v, bytes);
  // 1234 (0.01 m/s), 2, -876 (0.001 m/s^2), 900, 1500: big-endian, two's complement.
  EXPECT_EQ(Bytes(bytes.begin(), bytes.end()), (Bytes{0x04, 0xD2, 0x02, 0xFC, 0x94, 0x03, 0x84, 0x05, 0xDC}));
  const auto back = uds::decode_did(spec, bytes);
  ASSERT_TRUE(back);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR((*back)[i], v[i], 0.006) << i;
  const double huge[] = {1e9, -5, 1e9, -1e9, NAN};
  uds::encode_did(spec, huge, bytes);
  EXPECT_EQ(Bytes(bytes.begin(), bytes.end()), (Bytes{0xFF, 0xFF, 0x00, 0x7F, 0xFF, 0x80, 0x00, 0x00, 0x00}));
  EXPECT_FALSE(uds::decode_did(spec, Bytes(8))) << "a value of the wrong length is refused";
}

TEST_F(Uds, SessionControlAnswersWithItsTimingAndRefusesWhatItDoesNotHave) {
  EXPECT_EQ(ask({0x10, 0x03}), (Bytes{0x50, 0x03, 0x00, 0x32, 0x01, 0xF4})) << "P2 50 ms, P2* 5000 ms";
  EXPECT_EQ(server_.session(), uds::Session::extended);
  EXPECT_EQ(ask({0x10, 0x02}), nrc(0x10, 0x12)) << "no programming session";
  EXPECT_EQ(ask({0x10}), nrc(0x10, 0x13));
  EXPECT_EQ(ask({0x10, 0x01, 0x00}), nrc(0x10, 0x13));
  EXPECT_EQ(ask({0x10, 0x81}), Bytes{}) << "suppressed positive response";
  EXPECT_EQ(server_.session(), uds::Session::default_session);
  EXPECT_EQ(ask({0x22, 0xF1, 0x86}), (Bytes{0x62, 0xF1, 0x86, 0x01}));
}

TEST_F(Uds, TesterPresentKeepsTheSessionAndS3EndsIt) {
  EXPECT_EQ(ask({0x3E, 0x00}), (Bytes{0x7E, 0x00}));
  EXPECT_EQ(ask({0x3E, 0x80}), Bytes{});
  EXPECT_EQ(ask({0x3E, 0x01}), nrc(0x3E, 0x12));
  EXPECT_EQ(ask({0x3E}), nrc(0x3E, 0x13));
  ask({0x10, 0x03}, 10.0);
  ask({0x3E, 0x80}, 14.0);
  ask({0x3E, 0x80}, 18.5);
  EXPECT_EQ(ask({0x22, 0xF1, 0x86}, 23.0), (Bytes{0x62, 0xF1, 0x86, 0x03})) << "4.5 s apart: still extended";
  EXPECT_EQ(ask({0x22, 0xF1, 0x86}, 28.1), (Bytes{0x62, 0xF1, 0x86, 0x01})) << "5.1 s without a request: default";
}

TEST_F(Uds, AnUnknownServiceIsNotSupportedAndAnEmptyRequestGetsNoAnswer) {
  EXPECT_EQ(ask({0x31, 0x01, 0xFF, 0x00}), nrc(0x31, 0x11));
  EXPECT_EQ(ask({0x2E, 0xF1, 0x95, 0x00}), nrc(0x2E, 0x11)) << "nothing can be written";
  EXPECT_EQ(ask({}), Bytes{});
}

TEST_F(Uds, ReadDataByIdentifierGivesIdentityConfigurationAndLiveValues) {
  EXPECT_EQ(ask({0x22, 0xF1, 0x95}), (Bytes{0x62, 0xF1, 0x95, '1', '.', '2', '.', '3'}));
  EXPECT_EQ(ask({0x22, 0x01, 0x00}), (Bytes{0x62, 0x01, 0x00, 0x36, 0x10, 0xA6, 0x86}));
  // 2 cars, 4 bogies, car 1 motored, mode 1, 10000 us, 70000 kg, 90000 kg.
  EXPECT_EQ(ask({0x22, 0x01, 0x01}), (Bytes{0x62, 0x01, 0x01, 2, 4, 0x00, 0x01, 1, 0x27, 0x10, 0x00, 0x01, 0x11, 0x70,
                                            0x00, 0x01, 0x5F, 0x90}));
  live_.train.speed_mps = 20;
  live_.train.bogie_count = 4;
  live_.train.target_pressure_pa[3] = 351e3;
  live_.train.measured_pressure_pa[3] = 349.94e3;
  live_.periods = 123456;
  live_.worst_latency_s = 0.000321;
  const auto r = ask({0x22, 0x02, 0x00, 0x02, 0x01, 0x02, 0x02});
  ASSERT_EQ(r.size(), 1u + 3 * 2 + 9 + 65 + 38);
  EXPECT_EQ(Bytes(r.begin(), r.begin() + 5), (Bytes{0x62, 0x02, 0x00, 0x07, 0xD0})) << "2000 x 0.01 m/s";
  const std::size_t p = 1 + 2 + 9 + 2;  // bogie_pressures' value
  EXPECT_EQ(r[p], 4);
  EXPECT_EQ((Bytes{r[p + 1 + 2 * 3], r[p + 2 + 2 * 3]}), (Bytes{0x0D, 0xB6})) << "3510 x 100 Pa";
  EXPECT_EQ((Bytes{r[p + 33 + 2 * 3], r[p + 34 + 2 * 3]}), (Bytes{0x0D, 0xAB})) << "349.94 kPa: 3499 x 100 Pa";
  const auto counters = uds::decode_did(*uds::find_did(uds::did::counters), {r.data() + p + 65 + 2, 38});
  ASSERT_TRUE(counters);
  EXPECT_EQ((*counters)[1], 123456);
  EXPECT_NEAR((*counters)[3], 0.000321, 1e-9);
  EXPECT_EQ((*counters)[8], 4) << "this request is the server's fourth";
}

TEST_F(Uds, ReadDataByIdentifierRefusesMalformedAndUnknownRequests) {
  EXPECT_EQ(ask({0x22}), nrc(0x22, 0x13));
  EXPECT_EQ(ask({0x22, 0xF1}), nrc(0x22, 0x13));
  EXPECT_EQ(ask({0x22, 0xF1, 0x95, 0x02}), nrc(0x22, 0x13));
  EXPECT_EQ(ask({0x22, 0x12, 0x34}), nrc(0x22, 0x31));
  Bytes nine{0x22};
  for (int i = 0; i < 9; ++i) nine.insert(nine.end(), {0xF1, 0x86});
  EXPECT_EQ(ask(nine), nrc(0x22, 0x13)) << "at most 8 DIDs per request";
  EXPECT_EQ(ask({0x22, 0x12, 0x34, 0xF1, 0x86}), (Bytes{0x62, 0xF1, 0x86, 0x01})) << "unknown ones left out";
}

TEST_F(Uds, ReadDtcInformationCountsListsAndReportsSnapshotsAndExtendedData) {
  bd::FaultMemory memory;
  memory.begin_cycle({});
  bd::Snapshot s;
  s.speed_mps = 15;
  s.mode = 2;
  s.target_decel_mps2 = 0.8;
  s.measured_decel_mps2 = 0.75;
  s.beta_hat = -0.05;
  s.bogie_count = 4;
  s.target_pressure_pa[0] = 210e3;
  s.measured_pressure_pa[0] = 205e3;
  bd::ActiveDtcs active;
  active[kCommand] = true;
  memory.update(active, s, {100.0, 1'750'000'000.5});
  memory.update(active, s, {101.5, 1'750'000'002.0});  // confirmed after 1 s
  faults_ = memory.image();
  const std::uint8_t status = faults_.records[kCommand].status;
  ASSERT_EQ(status, 0x2F | 0x80);  // failed, this cycle, pending, confirmed, since clear; warning

  EXPECT_EQ(ask({0x19, 0x01, 0x08}), (Bytes{0x59, 0x01, 0xFF, 0x01, 0x00, 0x01}));
  EXPECT_EQ(ask({0x19, 0x02, 0x08}), (Bytes{0x59, 0x02, 0xFF, 0xD1, 0x00, 0x87, status})) << "U1100-87";
  const auto supported = ask({0x19, 0x0A});
  EXPECT_EQ(supported.size(), 3 + 4 * bp::kDtcCount);
  EXPECT_EQ(ask({0x19, 0x02, 0x00}), (Bytes{0x59, 0x02, 0xFF})) << "a mask of nothing matches nothing";

  const auto snap = ask({0x19, 0x04, 0xD1, 0x00, 0x87, 0x01});
  ASSERT_EQ(snap.size(), 8u + 2 + 9 + 2 + 65);
  EXPECT_EQ(Bytes(snap.begin(), snap.begin() + 10), (Bytes{0x59, 0x04, 0xD1, 0x00, 0x87, status, 0x01, 0x02, 0x02, 0x00}));
  const auto state = uds::decode_did(*uds::find_did(uds::did::train_state), {snap.data() + 10, 9});
  ASSERT_TRUE(state);
  EXPECT_NEAR((*state)[0], 15, 0.005);
  EXPECT_EQ((*state)[1], 2);
  EXPECT_NEAR((*state)[2], 0.8, 5e-4);
  EXPECT_NEAR((*state)[4], -0.05, 5e-4);
  const auto pressures = uds::decode_did(*uds::find_did(uds::did::bogie_pressures), {snap.data() + 21, 65});
  EXPECT_NEAR((*pressures)[1], 210e3, 50);
  EXPECT_NEAR((*pressures)[1 + 16], 205e3, 50);

  // Occurrences 1; first and last onset at UNIX second 1750000000; 0 cycles since it failed.
  EXPECT_EQ(ask({0x19, 0x06, 0xD1, 0x00, 0x87, 0xFF}),
            (Bytes{0x59, 0x06, 0xD1, 0x00, 0x87, status, 0x01, 0, 0, 0, 1, 0x02, 0x68, 0x4E, 0xE1, 0x80, 0x68, 0x4E,
                   0xE1, 0x80, 0x03, 0, 0}));
  EXPECT_EQ(ask({0x19, 0x06, 0xD1, 0x00, 0x87, 0x01}), (Bytes{0x59, 0x06, 0xD1, 0x00, 0x87, status, 0x01, 0, 0, 0, 1}));

  const auto never = bp::dtc_at(bp::dtc_index(bp::dtc_spec("overrun"), 0)).code;
  const std::uint8_t n[] = {static_cast<std::uint8_t>(never >> 16), static_cast<std::uint8_t>(never >> 8),
                            static_cast<std::uint8_t>(never)};
  EXPECT_EQ(ask({0x19, 0x04, n[0], n[1], n[2], 0x01}).size(), 6u) << "never failed: no snapshot record";
}

TEST_F(Uds, ReadDtcInformationRefusesMalformedAndUnknownRequests) {
  EXPECT_EQ(ask({0x19}), nrc(0x19, 0x13));
  EXPECT_EQ(ask({0x19, 0x01}), nrc(0x19, 0x13));
  EXPECT_EQ(ask({0x19, 0x02, 0xFF, 0x00}), nrc(0x19, 0x13));
  EXPECT_EQ(ask({0x19, 0x0A, 0x00}), nrc(0x19, 0x13));
  EXPECT_EQ(ask({0x19, 0x04, 0xD1, 0x00, 0x87}), nrc(0x19, 0x13));
  EXPECT_EQ(ask({0x19, 0x04, 0x12, 0x34, 0x56, 0x01}), nrc(0x19, 0x31)) << "no such DTC";
  EXPECT_EQ(ask({0x19, 0x04, 0xD1, 0x00, 0x87, 0x02}), nrc(0x19, 0x31)) << "one snapshot record";
  EXPECT_EQ(ask({0x19, 0x06, 0xD1, 0x00, 0x87, 0x04}), nrc(0x19, 0x31)) << "three extended records";
  EXPECT_EQ(ask({0x19, 0x03}), nrc(0x19, 0x12));
  EXPECT_EQ(ask({0x19, 0x82, 0xFF}), nrc(0x19, 0x12));
}

TEST_F(Uds, SecurityAccessNeedsTheExtendedSessionASeedAndTheRightKey) {
  EXPECT_EQ(ask({0x27, 0x01}), nrc(0x27, 0x7F)) << "not in the default session";
  ask({0x10, 0x03});
  EXPECT_EQ(ask({0x27, 0x02, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}), nrc(0x27, 0x24)) << "no seed yet";
  EXPECT_EQ(ask({0x27, 0x03}), nrc(0x27, 0x12));
  EXPECT_EQ(ask({0x27}), nrc(0x27, 0x13));
  EXPECT_EQ(ask({0x27, 0x01, 0x00}), nrc(0x27, 0x13));
  const auto seed = ask({0x27, 0x01});
  EXPECT_EQ(seed, (Bytes{0x67, 0x01, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}));
  EXPECT_EQ(ask({0x27, 0x02, 1, 2, 3}), nrc(0x27, 0x13));
  unlock();
  EXPECT_TRUE(server_.unlocked());
  EXPECT_EQ(ask({0x27, 0x01}), (Bytes{0x67, 0x01, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0})) << "unlocked";
  ask({0x10, 0x03});
  EXPECT_FALSE(server_.unlocked()) << "every session transition locks";
}

TEST_F(Uds, ThreeWrongKeysLockSecurityAccessOutForTenSeconds) {
  ask({0x10, 0x03}, 1.0);
  const Bytes wrong{0x27, 0x02, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  for (int i = 0; i < 2; ++i) {
    ask({0x27, 0x01}, 1.0);
    EXPECT_EQ(ask(wrong, 1.0), nrc(0x27, 0x35));
  }
  ask({0x27, 0x01}, 1.0);
  EXPECT_EQ(ask(wrong, 1.0), nrc(0x27, 0x36));
  EXPECT_EQ(server_.lockouts(), 1u);
  EXPECT_EQ(ask(wrong, 1.5), nrc(0x27, 0x24)) << "the seed answered one key";
  ask({0x3E, 0x80}, 5.0);
  ask({0x3E, 0x80}, 9.0);
  EXPECT_EQ(ask({0x27, 0x01}, 10.9), nrc(0x27, 0x37));
  EXPECT_EQ(ask({0x27, 0x01}, 11.1).size(), 18u) << "10 s later a seed again";
  unlock(11.2);
  EXPECT_EQ(server_.unlocks(), 1u);
}

TEST(UdsDid, ASnapshotRoundTripsThroughItsTwoDids) {
  bd::Snapshot s;
  s.speed_mps = 15.5;
  s.mode = 2;
  s.target_decel_mps2 = 0.8;
  s.measured_decel_mps2 = 0.75;
  s.beta_hat = -0.05;
  s.bogie_count = 4;
  s.target_pressure_pa[3] = 210e3;
  s.measured_pressure_pa[3] = 205e3;
  EXPECT_EQ(bd::snapshot_of_dids(bd::train_state_values(s), bd::bogie_pressure_values(s)), s);
}

TEST(UdsNoSecret, SecurityAccessIsRefusedSoNothingCanBeCleared) {
  bd::UdsServer server(identity(), {}, 5.0);
  std::array<std::uint8_t, bd::UdsServer::kMaxResponse> out{};
  const bd::LiveValues live;
  const bd::FaultImage faults;
  const Bytes extended{0x10, 0x03}, seed{0x27, 0x01};
  server.handle({extended, 1.0, {}}, live, faults, out);
  const auto a = server.handle({seed, 1.0, {}}, live, faults, out);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(a.length)), (Bytes{0x7F, 0x27, 0x22}));
}

TEST_F(Uds, ClearNeedsTheExtendedSessionAndSecurityAccessThenNamesWhatToClear) {
  EXPECT_EQ(ask({0x14, 0xFF, 0xFF, 0xFF}), nrc(0x14, 0x7F));
  EXPECT_FALSE(last_.clear);
  ask({0x10, 0x03});
  EXPECT_EQ(ask({0x14, 0xFF, 0xFF, 0xFF}), nrc(0x14, 0x33));
  EXPECT_FALSE(last_.clear);
  unlock();
  EXPECT_EQ(ask({0x14, 0xFF, 0xFF}), nrc(0x14, 0x13));
  EXPECT_EQ(ask({0x14, 0x00, 0x00, 0x01}), nrc(0x14, 0x31));
  EXPECT_FALSE(last_.clear);
  EXPECT_EQ(ask({0x14, 0xD1, 0x00, 0x87}), (Bytes{0x54}));
  ASSERT_TRUE(last_.clear);
  EXPECT_EQ(last_.clear->dtc, kCommand);
  EXPECT_EQ(ask({0x14, 0xFF, 0xFF, 0xFF}), (Bytes{0x54}));
  ASSERT_TRUE(last_.clear);
  EXPECT_FALSE(last_.clear->dtc) << "every DTC";
}

TEST_F(Uds, EveryTwoByteRequestGetsItsPositiveResponseOrAKnownNegativeOne) {
  const std::set<std::uint8_t> known{0x11, 0x12, 0x13, 0x22, 0x24, 0x31, 0x33, 0x7F};
  for (unsigned service = 0; service < 256; ++service) {
    for (unsigned sub = 0; sub < 256; ++sub) {
      const auto r = ask({static_cast<std::uint8_t>(service), static_cast<std::uint8_t>(sub)}, 1.0 + service);
      if (r.empty()) {
        EXPECT_TRUE(sub & 0x80) << "only a suppressed positive response is silent: " << service << " " << sub;
        continue;
      }
      if (r[0] == 0x7F) {
        ASSERT_EQ(r.size(), 3u);
        EXPECT_EQ(r[1], service);
        EXPECT_TRUE(known.count(r[2])) << std::hex << service << " " << sub << ": NRC " << int(r[2]);
      } else {
        EXPECT_EQ(r[0], service + 0x40);
      }
    }
  }
  ask({0x10, 0x01});
}
