// SocketCAN layer against a real kernel's vcan (run through tests/vm/run-in-vm).
#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "brake/proto/candump.hpp"
#include "brake/socketcan/can_socket.hpp"

namespace bs = brake::socketcan;
namespace bp = brake::proto;
using namespace std::chrono_literals;

namespace {

constexpr const char* kIface = "vcan0";

void run(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

// Waits up to `timeout` for one frame; false when none came.
bool receive_one(bs::CanSocket& socket, bs::Received& out, std::chrono::milliseconds timeout = 2000ms) {
  pollfd p{socket.native_handle(), POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
  const auto r = socket.receive(out);
  return r == bs::ReceiveResult::frame || r == bs::ReceiveResult::error_frame;
}

std::vector<bp::Frame> receive_all(bs::CanSocket& socket, std::chrono::milliseconds quiet = 300ms) {
  std::vector<bp::Frame> frames;
  bs::Received r;
  while (receive_one(socket, r, quiet)) frames.push_back(r.frame);
  return frames;
}

double realtime_s() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

TEST(SocketCan, FramesWeSendAreSeenByCandumpWithExactIdAndBytes) {
  std::vector<bp::Frame> sent;
  for (std::uint8_t len = 0; len <= 8; ++len) {
    bp::Frame s{.id = 0x100u + len, .extended = false, .len = len, .data = {}};
    bp::Frame e{.id = 0x1ABCDE00u + len, .extended = true, .len = len, .data = {}};
    for (std::uint8_t i = 0; i < len; ++i) {
      s.data[i] = static_cast<std::uint8_t>(0xA0 + i);
      e.data[i] = static_cast<std::uint8_t>(0x0F + 16 * i);
    }
    sent.push_back(s);
    sent.push_back(e);
  }
  const std::string log = "/tmp/candump-socketcan.log";
  run("(timeout 10 candump -L -n " + std::to_string(sent.size()) + " " + kIface + " > " + log + ") & echo $! > /tmp/candump.pid");
  std::this_thread::sleep_for(700ms);  // candump must be listening before we send
  bs::CanSocket socket(kIface, {});
  for (const auto& f : sent) ASSERT_EQ(socket.send(f), bs::SendResult::sent);
  run("while kill -0 $(cat /tmp/candump.pid) 2>/dev/null; do sleep 0.1; done");

  std::ifstream in(log);
  std::string line;
  std::size_t i = 0;
  for (; std::getline(in, line); ++i) {
    ASSERT_LT(i, sent.size());
    // candump -L: "(sec.usec) vcan0 ID#DATA", upper-case hex, 3 or 8 ID digits.
    EXPECT_EQ(line.substr(line.find(')') + 2), std::string(kIface) + " " + bp::format_cansend(sent[i])) << line;
  }
  EXPECT_EQ(i, sent.size());
}

TEST(SocketCan, FramesFromCansendArriveWithKernelTimestamps) {
  bs::CanSocket socket(kIface, {});
  const double before = realtime_s();
  run(std::string("cansend ") + kIface + " 123#DEADBEEF");
  run(std::string("cansend ") + kIface + " 1F000001#0102");
  const double after = realtime_s();
  bs::Received r;
  ASSERT_TRUE(receive_one(socket, r));
  EXPECT_EQ(r.frame.id, 0x123u);
  EXPECT_FALSE(r.frame.extended);
  ASSERT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  const double stamp = static_cast<double>(r.timestamp.tv_sec) + 1e-9 * static_cast<double>(r.timestamp.tv_nsec);
  EXPECT_GE(stamp, before);
  EXPECT_LE(stamp, after);
  ASSERT_TRUE(receive_one(socket, r));
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x1F000001u);
}

TEST(SocketCan, KernelFiltersDropWhatTheyShould) {
  const bs::Filter family_200[] = {bs::Filter::standard(0x200, 0x700)};
  bs::CanSocket filtered(kIface, family_200);
  for (const char* f : {"123#01", "205#02", "00000205#03", "2FF#04", "305#05", "200#R"})
    run(std::string("cansend ") + kIface + " " + f);
  const auto got = receive_all(filtered);
  ASSERT_EQ(got.size(), 2u);  // the extended 0x205 and the remote request do not pass
  EXPECT_EQ(got[0].id, 0x205u);
  EXPECT_FALSE(got[0].extended);
  EXPECT_EQ(got[1].id, 0x2FFu);
}

TEST(SocketCan, ExtendedFilterSelectsExtendedIdsOnly) {
  const bs::Filter f[] = {bs::Filter::extended_id(0x1ABC0000, 0x1FFF0000)};
  bs::CanSocket filtered(kIface, f);
  for (const char* frame : {"1ABC1234#01", "1ABD0000#02", "123#03"}) run(std::string("cansend ") + kIface + " " + frame);
  const auto got = receive_all(filtered);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x1ABC1234u);
}

TEST(SocketCan, ErrorFramesArriveOnlyWithTheErrorMask) {
  bs::CanSocket with_mask(kIface, {}, bs::error_all);
  bs::CanSocket without(kIface, {});
  run(std::string("cansend ") + kIface + " 20000040#0000000000000000");  // CAN_ERR_BUSOFF
  bs::Received r;
  pollfd p{with_mask.native_handle(), POLLIN, 0};
  ASSERT_GT(poll(&p, 1, 2000), 0);
  ASSERT_EQ(with_mask.receive(r), bs::ReceiveResult::error_frame);
  EXPECT_TRUE(r.error_class & bs::error_bus_off);
  EXPECT_TRUE(receive_all(without).empty());
}

TEST(SocketCan, SendOnADownInterfaceIsAValueNotAnException) {
  bs::CanSocket socket(kIface, {});
  run(std::string("ip link set ") + kIface + " down");
  const bp::Frame f{.id = 0x123, .extended = false, .len = 1, .data = {1}};
  EXPECT_EQ(socket.send(f), bs::SendResult::network_down);
  run(std::string("ip link set ") + kIface + " up");
  EXPECT_EQ(socket.send(f), bs::SendResult::sent);
}

TEST(SocketCan, MissingInterfaceFailsNamingIt) {
  try {
    bs::CanSocket socket("nosuchcan0", {});
    FAIL() << "opened a missing interface";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchcan0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such interface"), std::string::npos) << e.what();
  }
}

TEST(SocketCan, SixteenFiltersAllActAndASeventeenthIsRefusedNamingTheLimit) {
  std::vector<bs::Filter> filters;
  for (std::uint32_t id = 0x101; id <= 0x110; ++id) filters.push_back(bs::Filter::standard(id, 0x7FF));
  bs::CanSocket filtered(kIface, filters);
  for (const char* f : {"101#01", "108#02", "110#03", "111#04"}) run(std::string("cansend ") + kIface + " " + f);
  const auto got = receive_all(filtered);
  ASSERT_EQ(got.size(), 3u);  // the first, a middle and the last filter; 0x111 has none
  EXPECT_EQ(got[2].id, 0x110u);

  filters.push_back(bs::Filter::standard(0x111, 0x7FF));
  try {
    bs::CanSocket too_many(kIface, filters);
    FAIL() << "accepted 17 filters";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 16 CAN filters"), std::string::npos) << e.what();
  }
}
