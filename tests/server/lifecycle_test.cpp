// Post a mission, wait for its plan, fetch it: the main path through the server.
#include "test_server.hpp"
#include "waverley/server/store.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

void expect_plan_within_budget(const nlohmann::json& plan) {
  EXPECT_EQ(plan["plan_version"], 1);
  ASSERT_EQ(plan["vehicles"].size(), 1u);
  const auto& v = plan["vehicles"][0];
  EXPECT_EQ(v["id"], "asv-1");
  EXPECT_FALSE(v["tasks"].empty());
  EXPECT_LE(v["energy_mean_j"].get<double>(), v["budget_j"].get<double>());
  EXPECT_GT(plan["reward"].get<double>(), 0.0);
}

TEST(ServerLifecycle, HealthzNeedsNoToken) {
  TempDb db;
  TestServer server(db.path());
  auto r = server.client("").Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_json(r)["status"], "ok");
}

TEST(ServerLifecycle, PlansAMissionAndServesThePlan) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server);
  auto plan = server.client().Get("/v1/missions/" + id + "/plan");
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->status, 200) << plan->body;
  expect_plan_within_budget(body_json(plan));

  // One log line per request, and never a token.
  EXPECT_TRUE(server.wait_for_log("POST /v1/missions 201")) << server.log();
  EXPECT_TRUE(server.wait_for_log("GET /v1/missions/" + id + "/plan 200")) << server.log();
  EXPECT_EQ(server.log().find(kOperatorToken), std::string::npos);
}

// The operator page's list: newest first, named by the mission document, paged by ?limit.
TEST(ServerLifecycle, ListsMissionsNewestFirst) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    nlohmann::json m = medium_mission();
    m["name"] = "lake-" + std::to_string(i);
    auto r = cli.Post("/v1/missions", m.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201);
    ids.push_back(body_json(r)["id"]);
  }
  auto all = cli.Get("/v1/missions");
  ASSERT_TRUE(all);
  ASSERT_EQ(all->status, 200) << all->body;
  const auto list = body_json(all);
  ASSERT_EQ(list["missions"].size(), 3u);
  EXPECT_FALSE(list["more"].get<bool>());
  EXPECT_EQ(list["missions"][0]["id"], ids[2]);
  EXPECT_EQ(list["missions"][0]["name"], "lake-2");
  EXPECT_EQ(list["missions"][2]["name"], "lake-0");
  EXPECT_TRUE(list["missions"][0]["status"].is_string());
  auto page = cli.Get("/v1/missions?limit=2");
  ASSERT_TRUE(page);
  EXPECT_EQ(body_json(page)["missions"].size(), 2u);
  EXPECT_TRUE(body_json(page)["more"].get<bool>());
  auto bad = cli.Get("/v1/missions?limit=0");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(body_json(bad)["error"]["field"], "?limit");
}

TEST(ServerLifecycle, VehicleReadsOnlyItsOwnPlan) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server);
  auto own = server.client(kVehicleToken).Get("/v1/missions/" + id + "/vehicles/asv-1/plan");
  ASSERT_TRUE(own);
  ASSERT_EQ(own->status, 200) << own->body;
  const auto j = body_json(own);
  EXPECT_EQ(j["plan_version"], 1);
  EXPECT_EQ(j["vehicle"]["id"], "asv-1");
  EXPECT_FALSE(j["vehicle"]["tasks"].empty());

  auto other = server.client(kVehicleToken).Get("/v1/missions/" + id + "/vehicles/asv-2/plan");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 403);
  auto whole = server.client(kVehicleToken).Get("/v1/missions/" + id + "/plan");
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->status, 403);
  auto missing = server.client().Get("/v1/missions/" + id + "/vehicles/asv-2/plan");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(ServerLifecycle, PersistsAcrossRestart) {
  TempDb db;
  std::string id;
  {
    TestServer server(db.path());
    id = post_and_wait(server);
  }
  TestServer again(db.path());
  auto status = again.client().Get("/v1/missions/" + id);
  ASSERT_TRUE(status);
  ASSERT_EQ(status->status, 200);
  EXPECT_EQ(body_json(status)["status"], "ready");
  auto plan = again.client().Get("/v1/missions/" + id + "/plan");
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->status, 200);
  expect_plan_within_budget(body_json(plan));
}

TEST(ServerLifecycle, ResumesMissionsLeftQueued) {
  TempDb db;
  {
    // A previous process acknowledged the mission and died before planning it.
    Store store(db.path());
    store.insert_mission({"left-over", medium_mission().dump(), "planning", "", 1});
  }
  TestServer server(db.path());
  auto status = server.client().Get("/v1/missions/left-over?wait=20");
  ASSERT_TRUE(status);
  ASSERT_EQ(status->status, 200);
  EXPECT_EQ(body_json(status)["status"], "ready") << status->body;
}

}  // namespace
}  // namespace waverley::server::testing
