// Bearer tokens: 401 without or with a wrong token, 403 for a vehicle on operator endpoints,
// and a tokens file that is refused when it is unsafe.
#include "test_server.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

class ServerAuth : public ::testing::Test {
 protected:
  TempDb db_;
  TestServer server_{db_.path()};
};

TEST_F(ServerAuth, NoTokenIsUnauthorized) {
  for (const std::string path : {"/v1/missions/x", "/v1/missions/x/plan"}) {
    auto r = server_.client("").Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(body_json(r)["error"]["code"], "unauthorized");
  }
  auto r = server_.client("").Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
}

TEST_F(ServerAuth, WrongTokenIsUnauthorized) {
  auto r = server_.client("operator-token-0123456780").Get("/v1/missions/x");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_TRUE(server_.wait_for_log("GET /v1/missions/x 401"));
  EXPECT_EQ(server_.log().find("operator-token"), std::string::npos);
}

TEST_F(ServerAuth, VehicleTokenIsForbiddenOnOperatorEndpoints) {
  auto r = server_.client(kVehicleToken)
               .Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(body_json(r)["error"]["code"], "forbidden");
  r = server_.client(kVehicleToken).Get("/v1/missions/x");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
}

TEST(TokensFile, RefusesShortTokens) {
  try {
    parse_tokens(R"({"tokens": [{"token": "short", "role": "operator"}]})");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/tokens/0/token");
    EXPECT_EQ(std::string(e.what()).find("short"), std::string::npos) << "token leaked";
  }
}

TEST(TokensFile, RefusesBadRolesAndMissingVehicles) {
  EXPECT_THROW(parse_tokens(R"({"tokens": [{"token": "0123456789abcdef", "role": "admin"}]})"),
               Error);
  EXPECT_THROW(parse_tokens(R"({"tokens": [{"token": "0123456789abcdef", "role": "vehicle"}]})"),
               Error);
  EXPECT_THROW(parse_tokens(R"({"tokens": []})"), Error);
  EXPECT_THROW(parse_tokens("not json"), Error);
}

TEST(TokensFile, ConstantTimeEqual) {
  EXPECT_TRUE(constant_time_equal("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(constant_time_equal("0123456789abcdef", "0123456789abcdeF"));
  EXPECT_FALSE(constant_time_equal("0123456789abcdef", "0123456789abcde"));
}

}  // namespace
}  // namespace waverley::server::testing
