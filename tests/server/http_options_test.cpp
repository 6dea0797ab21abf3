// OPTIONS on every registered path (204 with Allow, no token) and CORS, which is off unless
// the server is configured with an origin (ServerConfig::cors_origin, --cors-origin).
#include "test_server.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

// A test server (test tokens, throwaway log) with CORS for `origin`.
class CorsServer {
 public:
  explicit CorsServer(const std::string& origin) {
    ServerConfig c = quiet_config(db_.path());
    c.cors_origin = origin;
    server_ = std::make_unique<Server>(std::move(c));
    server_->start();
  }
  httplib::Client client() const {
    httplib::Client cli("127.0.0.1", server_->port());
    validate_answers(cli, server_->port());
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    return cli;
  }

 private:
  TempDb db_;
  std::unique_ptr<Server> server_;
};

TEST(HttpOptions, OptionsAnswersAllowForRegisteredPathsAnd404Otherwise) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client("");  // no token: preflights carry none
  auto missions = cli.Options("/v1/missions");
  ASSERT_TRUE(missions);
  EXPECT_EQ(missions->status, 204);
  EXPECT_EQ(missions->get_header_value("Allow"), "GET, POST, OPTIONS");
  EXPECT_TRUE(missions->body.empty());
  auto telemetry = cli.Options("/v1/missions/m1/vehicles/asv-1/telemetry");
  ASSERT_TRUE(telemetry);
  EXPECT_EQ(telemetry->status, 204);
  EXPECT_EQ(telemetry->get_header_value("Allow"), "GET, POST, OPTIONS");
  auto unknown = cli.Options("/v1/nothing-here");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(body_json(unknown)["error"]["code"], "not_found");
  // Off by default: no CORS header on an OPTIONS answer or any other.
  EXPECT_FALSE(missions->has_header("Access-Control-Allow-Origin"));
  auto health = cli.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_FALSE(health->has_header("Access-Control-Allow-Origin"));
}

TEST(HttpOptions, CorsWhenConfiguredOnAnswersErrorsAndPreflights) {
  CorsServer server("https://ops.example.org");
  auto cli = server.client();
  auto health = cli.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->get_header_value("Access-Control-Allow-Origin"), "https://ops.example.org");
  EXPECT_EQ(health->get_header_value("Vary"), "Origin");
  EXPECT_NE(health->get_header_value("Access-Control-Expose-Headers").find("Retry-After"),
            std::string::npos);
  // Errors too, or a page could not read why it was refused.
  auto missing = cli.Get("/v1/missions/none");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(missing->get_header_value("Access-Control-Allow-Origin"), "https://ops.example.org");

  auto preflight = cli.Options("/v1/missions/m1/vehicles/asv-1/commands",
                               {{"Origin", "https://ops.example.org"},
                                {"Access-Control-Request-Method", "POST"},
                                {"Access-Control-Request-Headers", "authorization"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 204);
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Methods"), "GET, POST, OPTIONS");
  EXPECT_NE(preflight->get_header_value("Access-Control-Allow-Headers").find("Authorization"),
            std::string::npos);
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Origin"), "https://ops.example.org");
}

TEST(HttpOptions, AnyOriginNeedsNoVary) {
  CorsServer server("*");
  auto health = server.client().Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->get_header_value("Access-Control-Allow-Origin"), "*");
  EXPECT_FALSE(health->has_header("Vary"));
}

}  // namespace
}  // namespace waverley::server::testing
