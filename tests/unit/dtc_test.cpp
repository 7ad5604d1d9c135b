#include <gtest/gtest.h>

#include <set>

#include "brake/proto/dtc.hpp"

namespace bp = brake::proto;

TEST(Dtc, EveryGatewayHealthBitHasExactlyOneTrainLevelCode) {
  for (const auto& bit : bp::kFaultBitNames) {
    int codes = 0;
    for (const auto& s : bp::kDtcSpecs)
      if (s.fault_bit == bit.value) {
        ++codes;
        EXPECT_EQ(s.name, bit.name) << "a code is named as its fault bit";
        EXPECT_EQ(s.scope, bp::DtcScope::train);
      }
    EXPECT_EQ(codes, 1) << bit.name;
  }
}

TEST(Dtc, PerSenderCodesCoverEveryBogieAndCarAndAllCodesAreDistinct) {
  EXPECT_EQ(bp::kDtcCount, 16u + 1 + 2 * bp::kMaxBogies + bp::kMaxCars);
  std::set<std::uint32_t> codes;
  for (std::size_t i = 0; i < bp::kDtcCount; ++i) {
    const auto d = bp::dtc_at(i);
    EXPECT_TRUE(codes.insert(d.code).second) << bp::dtc_text(d.code);
    EXPECT_EQ(bp::dtc_index_of(d.code), i);
    EXPECT_EQ(bp::dtc_index(d.spec, d.instance), i);
  }
  EXPECT_FALSE(bp::dtc_index_of(0x123456).has_value());
}

TEST(Dtc, CodesReadAsIso15031LetterDigitsAndFailureType) {
  // U = 0b11 in the top two bits: 0xD1 0x00 is U1100; failure type 0x87 "missing message".
  const auto command = bp::dtc_at(bp::dtc_index(bp::dtc_spec("command_stale"), 0));
  EXPECT_EQ(command.code, 0xD10087u);
  EXPECT_EQ(bp::dtc_text(command.code), "U1100-87");
  // Car 2 bogie 1 is bogie instance 2; C = 0b01.
  const auto bogie = bp::dtc_at(bp::dtc_index(bp::dtc_spec("bogie_not_following"), 2));
  EXPECT_EQ(bp::dtc_text(bogie.code), "C1112-00");
  EXPECT_EQ(bp::dtc_sender(bogie), "car 2 bogie 1");
  EXPECT_EQ(bp::dtc_text(bp::dtc_at(bp::dtc_index(bp::dtc_spec("ed_feedback_missing"), 7)).code), "U1137-87");
}

TEST(Dtc, TheTableHasOneLinePerCodeWithItsMeaningAndAction) {
  const auto table = bp::dtc_table();
  EXPECT_EQ(static_cast<std::size_t>(std::count(table.begin(), table.end(), '\n')), bp::kDtcCount + 1);
  EXPECT_NE(table.find("U1100-87  command_stale"), std::string::npos) << table;
  EXPECT_NE(table.find("full-service braking"), std::string::npos);
  EXPECT_NE(table.find("car 8 bogie 2"), std::string::npos);
}
