#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "brake/proto/dbc.hpp"

// proto/brake.dbc is committed for tools that cannot run brakectl; it must be
// exactly what the catalogue generates. Regenerate: build/proto/brakectl dbc > proto/brake.dbc
TEST(Dbc, CommittedFileEqualsGenerated) {
  std::ifstream in(BRAKE_SOURCE_DIR "/proto/brake.dbc");
  ASSERT_TRUE(in) << "proto/brake.dbc missing";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), brake::proto::make_dbc())
      << "proto/brake.dbc is stale: run build/proto/brakectl dbc > proto/brake.dbc";
}

TEST(Dbc, HasNodesMessagesScalingCommentsAndValueTables) {
  const auto dbc = brake::proto::make_dbc();
  EXPECT_NE(dbc.find("BU_: Gateway Gateway_N1 Tcms Bogie_C1B1"), std::string::npos);
  EXPECT_NE(dbc.find("BO_ 1290 GatewaySupervision_N1: 8 Gateway_N1"), std::string::npos) << "0x50A, hot standby";
  EXPECT_NE(dbc.find("VAL_ 1282 role 0 \"single\" 1 \"listening\" 2 \"standby\" 3 \"master\" ;"), std::string::npos);
  EXPECT_NE(dbc.find("BO_ 517 BogieFeedback_C3B2: 8 Bogie_C3B2"), std::string::npos);
  EXPECT_NE(dbc.find(" SG_ cylinder_pressure : 42|10@1+ (1000,0) [0|1000000] \"Pa\" Gateway"), std::string::npos);
  EXPECT_NE(dbc.find(" SG_ beta_hat : 15|12@1+ (0.001,-2.048) [-2.048|2.047] \"m/s^2\" Vector__XXX"),
            std::string::npos);
  EXPECT_NE(dbc.find("VAL_ 256 brake_mode 0 \"release\" 1 \"service\" 2 \"fast\" 3 \"emergency\" 4 \"ato\" ;"),
            std::string::npos);
  EXPECT_NE(dbc.find("CM_ BO_ 1024 "), std::string::npos);
  EXPECT_NE(dbc.find("BO_ 1031 CarTarget_C8: 8 Gateway"), std::string::npos);
}
