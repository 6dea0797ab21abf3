// A server killed with SIGKILL loses nothing it acknowledged: the server runs in a forked child
// (so the kill is real), and a fresh server on the same database file serves what it answered.
#include "test_server.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

TEST(ServerSigkill, RestartServesEverythingAcknowledged) {
  TempDb db;
  ForkedServer child(db.path());
  ASSERT_TRUE(child.started());
  httplib::Client cli = child.client();

  auto first = cli.Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 201);
  const std::string planned = body_json(first)["id"];
  auto ready = cli.Get("/v1/missions/" + planned + "?wait=20");
  ASSERT_TRUE(ready);
  ASSERT_EQ(body_json(ready)["status"], "ready");
  // Acknowledged but (very likely) not planned yet when the kill lands.
  auto second = cli.Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(second);
  ASSERT_EQ(second->status, 201);
  const std::string pending = body_json(second)["id"];

  ASSERT_TRUE(child.kill_hard());

  TestServer again(db.path());
  auto plan = again.client().Get("/v1/missions/" + planned + "/plan");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200) << plan->body;
  EXPECT_EQ(body_json(plan)["plan_version"], 1);
  auto resumed = again.client().Get("/v1/missions/" + pending + "?wait=20");
  ASSERT_TRUE(resumed);
  ASSERT_EQ(resumed->status, 200);
  EXPECT_EQ(body_json(resumed)["status"], "ready") << resumed->body;
}

}  // namespace
}  // namespace waverley::server::testing
