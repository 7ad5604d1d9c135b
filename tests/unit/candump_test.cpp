#include <gtest/gtest.h>

#include "brake/proto/candump.hpp"
#include "brake/proto/codec.hpp"

namespace bp = brake::proto;

TEST(Candump, LogFormatStandardId) {
  std::string error;
  const auto line = bp::parse_candump_line("(1700000000.123456) vcan0 123#DEADBEEF", error);
  ASSERT_TRUE(line) << error;
  EXPECT_DOUBLE_EQ(*line->timestamp_s, 1700000000.123456);
  EXPECT_EQ(line->interface, "vcan0");
  EXPECT_EQ(line->frame.id, 0x123u);
  EXPECT_FALSE(line->frame.extended);
  ASSERT_EQ(line->frame.len, 4);
  EXPECT_EQ(line->frame.data[0], 0xDE);
  EXPECT_EQ(line->frame.data[3], 0xEF);
}

TEST(Candump, LogFormatExtendedIdAndEmptyData) {
  std::string error;
  const auto line = bp::parse_candump_line("(1.5) can1 1ABCDEF0#", error);
  ASSERT_TRUE(line) << error;
  EXPECT_TRUE(line->frame.extended);
  EXPECT_EQ(line->frame.id, 0x1ABCDEF0u);
  EXPECT_EQ(line->frame.len, 0);
}

TEST(Candump, ScreenFormat) {
  std::string error;
  const auto line = bp::parse_candump_line("  vcan0  123   [4]  DE AD BE EF", error);
  ASSERT_TRUE(line) << error;
  EXPECT_FALSE(line->timestamp_s);
  EXPECT_EQ(line->frame.id, 0x123u);
  ASSERT_EQ(line->frame.len, 4);
  EXPECT_EQ(line->frame.data[1], 0xAD);
}

TEST(Candump, ScreenFormatExtendedWithTimestampAndAscii) {
  std::string error;
  const auto line = bp::parse_candump_line(" (1700000000.000001)  vcan0  12345678   [2]  41 42   'AB'", error);
  ASSERT_TRUE(line) << error;
  EXPECT_TRUE(line->frame.extended);
  EXPECT_EQ(line->frame.id, 0x12345678u);
  EXPECT_EQ(line->frame.data[1], 0x42);
}

TEST(Candump, RemoteRequestAndErrorFrame) {
  std::string error;
  auto rtr = bp::parse_candump_line("  vcan0  123   [2]  remote request", error);
  ASSERT_TRUE(rtr) << error;
  EXPECT_TRUE(rtr->remote);
  auto err = bp::parse_candump_line("(0.1) vcan0 20000040#0000000000000000", error);
  ASSERT_TRUE(err) << error;
  EXPECT_TRUE(err->error_frame);
  EXPECT_EQ(err->frame.id, 0x40u);  // CAN_ERR_BUSOFF class
}

TEST(Candump, MalformedLinesSayWhy) {
  std::string error;
  EXPECT_FALSE(bp::parse_candump_line("(1.0) vcan0 12#00", error));
  EXPECT_NE(error.find("bad CAN ID"), std::string::npos) << error;
  EXPECT_FALSE(bp::parse_candump_line("(1.0) vcan0 123#0", error));
  EXPECT_NE(error.find("bad data"), std::string::npos) << error;
  EXPECT_FALSE(bp::parse_candump_line("  vcan0  123   [9]  00", error));
  EXPECT_NE(error.find("length"), std::string::npos) << error;
  EXPECT_FALSE(bp::parse_candump_line("  vcan0  123   [4]  00 11", error));
  EXPECT_NE(error.find("data bytes"), std::string::npos) << error;
  EXPECT_FALSE(bp::parse_candump_line("(x) vcan0 123#00", error));
  EXPECT_NE(error.find("timestamp"), std::string::npos) << error;
  EXPECT_FALSE(bp::parse_candump_line("   ", error));
  EXPECT_TRUE(error.empty());
}

TEST(Candump, FormatIsCansendSyntaxAndParsesBack) {
  bp::Frame f{.id = 0x1F334455, .extended = true, .len = 3, .data = {0x01, 0xAB, 0xFF}};
  EXPECT_EQ(bp::format_cansend(f), "1F334455#01ABFF");
  std::string error;
  auto back = bp::parse_cansend(bp::format_cansend(f), error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->frame, f);
  bp::Frame s{.id = 0x7, .extended = false, .len = 0, .data = {}};
  EXPECT_EQ(bp::format_cansend(s), "007#");
}

TEST(Candump, EncodedFrameDecodesBackFromALogLine) {
  const auto& m = bp::spec(bp::MessageKind::ed_feedback);
  const std::array<double, bp::ed_feedback::count> v{42.3e3, 80e3, 0, 0};
  bp::Frame f;
  ASSERT_TRUE(bp::pack(m, 1, 9, v, f).ok);
  std::string error;
  auto line = bp::parse_candump_line("(12.000000) vcan0 " + bp::format_cansend(f), error);
  ASSERT_TRUE(line) << error;
  bp::Decoded d;
  ASSERT_EQ(bp::unpack(line->frame, d), bp::FrameError::none);
  EXPECT_NEAR(d.values[bp::ed_feedback::ed_force_achieved], 42.3e3, 50);
  EXPECT_NEAR(d.values[bp::ed_feedback::ed_force_available], 80e3, 50);
  EXPECT_EQ(d.instance, 1);
}

TEST(Candump, TheRecorderWritesCandumpLogLinesThatParseBack) {
  bp::Frame f;
  f.id = 0x501;
  f.len = 8;
  f.data = {0x12, 0x34, 0, 0, 0, 0, 0xAB, 0xCD};
  const auto text = bp::format_candump_log(1765836802.000002, "can0", f, false);
  EXPECT_EQ(text, "(1765836802.000002) can0 501#123400000000ABCD");
  std::string error;
  const auto back = bp::parse_candump_line(text, error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->frame, f);
  // An error frame: its class bits with CAN_ERR_FLAG, as candump writes it.
  bp::Frame e;
  e.id = 0x40;  // bus-off
  e.len = 8;
  const auto err = bp::format_candump_log(12.5, "can0", e, true);
  EXPECT_EQ(err, "(0000000012.500000) can0 20000040#0000000000000000");
  const auto parsed = bp::parse_candump_line(err, error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_TRUE(parsed->error_frame);
  EXPECT_EQ(parsed->frame.id, 0x40u);
}
