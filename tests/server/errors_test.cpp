// The one error shape for bad input, unknown ids and wrong methods; the server keeps serving.
#include "test_server.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

void expect_error(const httplib::Result& r, int status, const std::string& code,
                  const std::string& field = {}) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  const auto j = body_json(r);
  ASSERT_TRUE(j.contains("error")) << r->body;
  EXPECT_EQ(j["error"]["code"], code) << r->body;
  EXPECT_TRUE(j["error"]["message"].is_string());
  if (!field.empty()) {
    EXPECT_EQ(j["error"]["field"], field) << r->body;
  }
}

class ServerErrors : public ::testing::Test {
 protected:
  TempDb db_;
  TestServer server_{db_.path()};
};

TEST_F(ServerErrors, InvalidMissionNamesTheField) {
  auto m = medium_mission();
  m["features"][1]["properties"]["reward"] = -1;
  expect_error(server_.client().Post("/v1/missions", m.dump(), "application/json"), 400,
               "invalid_field", "/features/1/properties/reward");
}

TEST_F(ServerErrors, MalformedJsonIsAParseError) {
  expect_error(server_.client().Post("/v1/missions", "{\"version\": 1,", "application/json"), 400,
               "parse_error");
}

TEST_F(ServerErrors, VesselFilesAreNotReadFromDisk) {
  auto m = medium_mission();
  m["vehicles"][0]["vessel"] = "/etc/passwd";
  auto r = server_.client().Post("/v1/missions", m.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404) << r->body;
}

TEST_F(ServerErrors, UnknownIdIsNotFound) {
  expect_error(server_.client().Get("/v1/missions/nope"), 404, "not_found");
  expect_error(server_.client().Get("/v1/missions/nope/plan"), 404, "not_found");
  expect_error(server_.client().Get("/v1/nothing-here"), 404, "not_found");
}

TEST_F(ServerErrors, WrongMethodIsNotAllowed) {
  auto r = server_.client().Delete("/v1/missions/nope");
  expect_error(r, 405, "method_not_allowed");
  EXPECT_EQ(r->get_header_value("Allow"), "GET");
  expect_error(server_.client().Get("/v1/missions"), 405, "method_not_allowed");
  expect_error(server_.client().Post("/healthz", "", "application/json"), 405,
               "method_not_allowed");
}

TEST_F(ServerErrors, BadWaitParameter) {
  expect_error(server_.client().Get("/v1/missions/nope?wait=soon"), 400, "invalid_field", "?wait");
}

TEST_F(ServerErrors, KeepsServingAfterBadInput) {
  server_.client().Post("/v1/missions", "\xff\xfe", "application/json");
  auto r = server_.client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServerErrors, OversizedBodyIsTooLarge) {
  const std::string huge(5u << 20, ' ');  // over the default 4 MiB limit
  expect_error(server_.client().Post("/v1/missions", huge, "application/json"), 413, "too_large");
  auto r = server_.client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServerErrors, OverLimitMissionIsTooLarge) {
  auto m = medium_mission();
  m["planner"]["samples"] = 1000000;  // valid for the protocol, over the server limit
  expect_error(server_.client().Post("/v1/missions", m.dump(), "application/json"), 413,
               "too_large", "/planner/samples");
}

TEST(ServerQueue, FullQueueIsServiceUnavailable) {
  TempDb db;
  TestServer server(db.path(), true, 0);  // a queue that holds nothing is always full
  expect_error(server.client().Post("/v1/missions", medium_mission().dump(), "application/json"),
               503, "queue_full");
  auto r = server.client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

}  // namespace
}  // namespace waverley::server::testing
