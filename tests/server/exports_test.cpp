// The export endpoints over HTTP: plan.geojson and the per-vehicle QGroundControl .plan of a
// planned mission, their access rules and versions. (Conversions: plan_export_test.cpp.)
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <map>

namespace waverley::server::testing {
namespace {

using nlohmann::json;

std::string task_id(const json& entry) { return entry.is_string() ? entry : entry["id"]; }

// id -> [lon, lat] from the posted mission file.
std::map<std::string, json> mission_points() {
  std::map<std::string, json> out;
  const json mission = medium_mission();
  for (const auto& f : mission["features"]) {
    const auto& p = f["properties"];
    out[p.value("home", false) ? "home" : p["id"].get<std::string>()] =
        f["geometry"]["coordinates"];
  }
  return out;
}

TEST(ServerExports, PlanGeoJsonMatchesThePlan) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server);
  const json plan = body_json(server.client().Get("/v1/missions/" + id + "/plan"));
  auto r = server.client().Get("/v1/missions/" + id + "/plan.geojson");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/geo+json");
  const json doc = body_json(r);
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_EQ(doc["plan_version"], 1);
  EXPECT_EQ(doc["mission"], id);

  const auto points = mission_points();
  const auto& route_tasks = plan["vehicles"][0]["tasks"];
  std::map<std::string, int> order;
  for (std::size_t k = 0; k < route_tasks.size(); ++k) order[task_id(route_tasks[k])] = k + 1;
  int task_points = 0, lines = 0;
  for (const auto& f : doc["features"]) {
    const auto& p = f["properties"];
    if (f["geometry"]["type"] == "LineString") {
      ++lines;
      EXPECT_EQ(p["vehicle"], "asv-1");
      const auto& c = f["geometry"]["coordinates"];
      ASSERT_EQ(c.size(), route_tasks.size() + 2);
      EXPECT_EQ(c.front(), points.at("home"));
      EXPECT_EQ(c.back(), points.at("home"));
      for (std::size_t k = 0; k < route_tasks.size(); ++k) {
        EXPECT_EQ(c[k + 1], points.at(task_id(route_tasks[k])));
      }
      EXPECT_EQ(p["energy_mean_j"], plan["vehicles"][0]["energy_mean_j"]);
      EXPECT_EQ(p["energy_std_j"], plan["vehicles"][0]["energy_std_j"]);
    } else if (p.value("home", false)) {
      EXPECT_EQ(f["geometry"]["coordinates"], points.at("home"));
    } else {
      ++task_points;
      const std::string tid = p["id"];
      EXPECT_EQ(f["geometry"]["coordinates"], points.at(tid));
      if (order.count(tid)) {
        EXPECT_EQ(p["order"], order[tid]);
        EXPECT_EQ(p["vehicle"], "asv-1");
      } else {
        EXPECT_TRUE(p["order"].is_null());
        EXPECT_TRUE(p["vehicle"].is_null());
      }
    }
  }
  EXPECT_EQ(task_points, 14);
  EXPECT_EQ(lines, 1);

  // Versions, access, unknown missions.
  EXPECT_EQ(server.client().Get("/v1/missions/" + id + "/plan.geojson?version=1")->status, 200);
  auto v2 = server.client().Get("/v1/missions/" + id + "/plan.geojson?version=2");
  EXPECT_EQ(v2->status, 404);
  EXPECT_EQ(body_json(v2)["error"]["field"], "?version");
  EXPECT_EQ(server.client().Get("/v1/missions/" + id + "/plan.geojson?version=zero")->status, 400);
  EXPECT_EQ(server.client().Get("/v1/missions/nope/plan.geojson")->status, 404);
  EXPECT_EQ(server.client(kVehicleToken).Get("/v1/missions/" + id + "/plan.geojson")->status, 403);
  EXPECT_EQ(server.client("").Get("/v1/missions/" + id + "/plan.geojson")->status, 401);
}

TEST(ServerExports, QgcPlanForTheVehicle) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server);
  const json plan = body_json(server.client().Get("/v1/missions/" + id + "/plan"));
  const std::string target = "/v1/missions/" + id + "/vehicles/asv-1/mission.plan";
  auto r = server.client(kVehicleToken).Get(target);  // the vehicle's own token
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_NE(r->get_header_value("Content-Disposition").find(".plan"), std::string::npos);
  const json doc = body_json(r);
  EXPECT_EQ(doc["fileType"], "Plan");
  const auto& items = doc["mission"]["items"];
  const auto& tasks = plan["vehicles"][0]["tasks"];
  ASSERT_EQ(items.size(), tasks.size() + 1);
  const auto points = mission_points();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const json lonlat = k < tasks.size() ? points.at(task_id(tasks[k])) : points.at("home");
    EXPECT_EQ(items[k]["command"], 16);
    EXPECT_EQ(items[k]["params"][4], lonlat[1]);  // lat
    EXPECT_EQ(items[k]["params"][5], lonlat[0]);  // lon
  }
  EXPECT_EQ(server.client().Get(target)->status, 200);  // operators too
  EXPECT_EQ(server.client().Get(target + "?version=1")->status, 200);
  EXPECT_EQ(server.client().Get(target + "?version=7")->status, 404);
  EXPECT_EQ(server.client(kVehicleToken)
                .Get("/v1/missions/" + id + "/vehicles/asv-2/mission.plan")
                ->status,
            403);
  EXPECT_EQ(server.client().Get("/v1/missions/" + id + "/vehicles/asv-2/mission.plan")->status,
            404);
  EXPECT_EQ(server.client("").Get(target)->status, 401);
}

}  // namespace
}  // namespace waverley::server::testing
