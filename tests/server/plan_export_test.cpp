// The pure plan exports (plan_export.hpp) against the mission they come from: coordinate order,
// the task each feature or item stands for, and the QGroundControl item fields. No server.
#include "waverley/server/plan_export.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/missions.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace waverley::server {
namespace {

using nlohmann::json;

std::string medium_text() {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-medium.geojson");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const protocol::Task& task(const protocol::Mission& m, const std::string& id) {
  for (const auto& t : m.tasks) {
    if (t.id == id) return t;
  }
  throw std::runtime_error("no task " + id);
}

// m2 (hold 30 s) then m7, as an id and as an object with an id (both plan forms).
json two_task_plan() {
  return {{"vehicles",
           {{{"id", "asv-1"},
             {"tasks", {"m2", {{"id", "m7"}, {"lat", 0.0}, {"lon", 0.0}}}},
             {"reward", 16.0},
             {"energy_mean_j", 1234.5},
             {"energy_std_j", 67.8},
             {"budget_j", 47200.0},
             {"p_exceed_gaussian", 0.0},
             {"p_exceed_scenarios", nullptr}}}},
          {"unassigned", json::array()}};
}

TEST(PlanExport, GeoJsonIsLonLatFromTheMission) {
  const protocol::Mission m = parse_mission_body(medium_text());
  const auto doc = plan_geojson(m, two_task_plan());
  EXPECT_EQ(doc["type"], "FeatureCollection");
  const auto& features = doc["features"];
  // home + 14 tasks + 1 route
  ASSERT_EQ(features.size(), 1 + m.tasks.size() + 1);

  // Home: the file's coordinates, [lon, lat].
  const auto& home = features[0];
  EXPECT_EQ(home["geometry"]["type"], "Point");
  EXPECT_DOUBLE_EQ(home["geometry"]["coordinates"][0].get<double>(), 147.188485);
  EXPECT_DOUBLE_EQ(home["geometry"]["coordinates"][1].get<double>(), -41.431043);
  EXPECT_EQ(home["properties"]["home"], true);

  int assigned = 0;
  for (std::size_t k = 1; k <= m.tasks.size(); ++k) {
    const auto& f = features[k];
    const auto& p = f["properties"];
    const protocol::Task& t = task(m, p["id"]);
    EXPECT_EQ(f["geometry"]["type"], "Point");
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][0].get<double>(), t.position.geo.lon_deg);
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][1].get<double>(), t.position.geo.lat_deg);
    EXPECT_DOUBLE_EQ(p["reward"].get<double>(), t.reward);
    EXPECT_EQ(p["kind"], std::string(protocol::to_string(t.kind)));
    if (t.id == "m2" || t.id == "m7") {
      ++assigned;
      EXPECT_EQ(p["vehicle"], "asv-1");
      EXPECT_EQ(p["order"], t.id == "m2" ? 1 : 2);
      EXPECT_EQ(p["status"], "planned");
    } else {
      EXPECT_TRUE(p["vehicle"].is_null()) << t.id;
      EXPECT_TRUE(p["order"].is_null()) << t.id;
      EXPECT_EQ(p["status"], "unassigned");
    }
  }
  EXPECT_EQ(assigned, 2);
  EXPECT_DOUBLE_EQ(features[2]["properties"]["hold_s"].get<double>(), 30.0);  // m2

  // Route: home -> m2 -> m7 -> home, [lon, lat], with the plan's figures.
  const auto& route = features.back();
  EXPECT_EQ(route["geometry"]["type"], "LineString");
  const auto& c = route["geometry"]["coordinates"];
  ASSERT_EQ(c.size(), 4u);
  const auto expect_at = [&](const json& xy, const protocol::LatLon& p) {
    EXPECT_DOUBLE_EQ(xy[0].get<double>(), p.lon_deg);
    EXPECT_DOUBLE_EQ(xy[1].get<double>(), p.lat_deg);
  };
  expect_at(c[0], m.home_geo);
  expect_at(c[1], task(m, "m2").position.geo);
  expect_at(c[2], task(m, "m7").position.geo);  // from the mission, not the plan's 0/0
  expect_at(c[3], m.home_geo);
  EXPECT_EQ(route["properties"]["vehicle"], "asv-1");
  EXPECT_DOUBLE_EQ(route["properties"]["energy_mean_j"].get<double>(), 1234.5);
  EXPECT_DOUBLE_EQ(route["properties"]["energy_std_j"].get<double>(), 67.8);
  EXPECT_DOUBLE_EQ(route["properties"]["reward"].get<double>(), 16.0);
  EXPECT_TRUE(route["properties"]["p_exceed_scenarios"].is_null());
}

TEST(PlanExport, RouteStartsWhereThePlanSays) {
  const protocol::Mission m = parse_mission_body(medium_text());
  json plan = two_task_plan();
  plan["vehicles"][0]["start"] = {{"lat", -41.4305}, {"lon", 147.1881}, {"x_m", 1.0}};
  const auto doc = plan_geojson(m, plan);
  const auto& c = doc["features"].back()["geometry"]["coordinates"];
  EXPECT_DOUBLE_EQ(c[0][0].get<double>(), 147.1881);
  EXPECT_DOUBLE_EQ(c[0][1].get<double>(), -41.4305);
}

TEST(PlanExport, ReplannedTasksKeepTheirVehicle) {
  const protocol::Mission m = parse_mission_body(medium_text());
  json plan = two_task_plan();
  plan["vehicles"][0]["completed"] = {"m1"};
  plan["vehicles"][0]["skipped"] = {"m3"};
  const auto doc = plan_geojson(m, plan);
  const auto& m1 = doc["features"][1]["properties"];
  const auto& m3 = doc["features"][3]["properties"];
  ASSERT_EQ(m1["id"], "m1");
  EXPECT_EQ(m1["status"], "completed");
  EXPECT_EQ(m1["vehicle"], "asv-1");
  EXPECT_TRUE(m1["order"].is_null());
  ASSERT_EQ(m3["id"], "m3");
  EXPECT_EQ(m3["status"], "skipped");
}

TEST(PlanExport, QgcPlanItemsFollowTheRoute) {
  const protocol::Mission m = parse_mission_body(medium_text());
  const auto doc = qgc_plan(m, two_task_plan(), "asv-1");
  EXPECT_EQ(doc["fileType"], "Plan");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["groundStation"], "QGroundControl");
  EXPECT_EQ(doc["geoFence"]["version"], 2);
  EXPECT_EQ(doc["rallyPoints"]["points"], json::array());
  const auto& mission = doc["mission"];
  EXPECT_EQ(mission["version"], 2);
  EXPECT_EQ(mission["vehicleType"], kMavTypeSurfaceBoat);
  EXPECT_DOUBLE_EQ(mission["cruiseSpeed"].get<double>(), m.vehicles[0].speed_mps());
  EXPECT_GT(mission["cruiseSpeed"].get<double>(), 0.0);
  // plannedHomePosition is [lat, lon, alt] (QGC order, unlike GeoJSON).
  EXPECT_DOUBLE_EQ(mission["plannedHomePosition"][0].get<double>(), -41.431043);
  EXPECT_DOUBLE_EQ(mission["plannedHomePosition"][1].get<double>(), 147.188485);
  EXPECT_EQ(mission["plannedHomePosition"][2], 0);

  const auto& items = mission["items"];
  ASSERT_EQ(items.size(), 3u);  // m2, m7, home
  const protocol::LatLon expected[] = {task(m, "m2").position.geo, task(m, "m7").position.geo,
                                       m.home_geo};
  const double holds[] = {30.0, 0.0, 0.0};
  const double radius = m.vehicles[0].vessel.control.arrival_radius_m > 0
                            ? m.vehicles[0].vessel.control.arrival_radius_m
                            : kDefaultAcceptanceRadiusM;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto& item = items[k];
    EXPECT_EQ(item["type"], "SimpleItem");
    EXPECT_EQ(item["command"], kMavCmdNavWaypoint);
    EXPECT_EQ(item["frame"], kMavFrameGlobalRelativeAlt);
    EXPECT_EQ(item["doJumpId"], static_cast<int>(k + 1));
    EXPECT_EQ(item["autoContinue"], true);
    const auto& p = item["params"];
    ASSERT_EQ(p.size(), 7u);
    EXPECT_DOUBLE_EQ(p[0].get<double>(), holds[k]);
    EXPECT_DOUBLE_EQ(p[1].get<double>(), radius);
    EXPECT_TRUE(p[3].is_null());
    EXPECT_DOUBLE_EQ(p[4].get<double>(), expected[k].lat_deg);
    EXPECT_DOUBLE_EQ(p[5].get<double>(), expected[k].lon_deg);
    EXPECT_EQ(p[6], 0);
  }
}

TEST(PlanExport, EmptyRouteIsHomeOnlyAndUnknownsAreErrors) {
  const protocol::Mission m = parse_mission_body(medium_text());
  json plan = {{"vehicles", {{{"id", "asv-1"}, {"tasks", json::array()}}}}};
  const auto qgc = qgc_plan(m, plan, "asv-1");
  ASSERT_EQ(qgc["mission"]["items"].size(), 1u);  // QGC needs at least one item
  EXPECT_DOUBLE_EQ(qgc["mission"]["items"][0]["params"][4].get<double>(), m.home_geo.lat_deg);
  const auto geo = plan_geojson(m, plan);
  EXPECT_EQ(geo["features"].back()["geometry"]["coordinates"].size(), 2u);  // home -> home

  try {
    qgc_plan(m, plan, "asv-9");
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
  }
  plan["vehicles"][0]["tasks"] = {"no-such-task"};
  EXPECT_THROW(plan_geojson(m, plan), Error);
  EXPECT_THROW(qgc_plan(m, plan, "asv-1"), Error);
}

}  // namespace
}  // namespace waverley::server
