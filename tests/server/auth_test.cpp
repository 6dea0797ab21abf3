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

// The operator page asks who its token is, to show what the role allows.
TEST_F(ServerAuth, SessionSaysWhoTheTokenIs) {
  const auto session = [&](const std::string& token) {
    auto r = server_.client(token).Get("/v1/session");
    EXPECT_TRUE(r);
    return std::make_pair(r->status, r->status == 200 ? body_json(r) : nlohmann::json());
  };
  EXPECT_EQ(session(kOperatorToken).second["role"], "operator");
  EXPECT_EQ(session(kViewerToken).second["role"], "viewer");
  const auto vehicle = session(kVehicleToken).second;
  EXPECT_EQ(vehicle["role"], "vehicle");
  EXPECT_EQ(vehicle["vehicle"], "asv-1");
  EXPECT_EQ(session("").first, 401);
}

// A viewer reads what an operator reads and changes nothing.
TEST_F(ServerAuth, ViewerReadsButDoesNotWrite) {
  auto created = server_.client().Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201);
  const std::string id = body_json(created)["id"];
  auto viewer = server_.client(kViewerToken);
  auto status = viewer.Get("/v1/missions/" + id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  auto list = viewer.Get("/v1/missions");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  auto post = viewer.Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 403);
  EXPECT_NE(body_json(post)["error"]["message"].get<std::string>().find("viewer"),
            std::string::npos);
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
