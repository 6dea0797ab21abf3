// The GeoJSON mission format: same meaning as the native format, round trips, and errors that
// name the feature and field.
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::protocol::test {
namespace {

TEST(GeoJsonMission, ParsesValues) {
  const Mission m = parse(geojson_mission());
  EXPECT_EQ(m.name, "unit-geojson");
  EXPECT_DOUBLE_EQ(m.home_geo.lat_deg, kDatumLat);
  EXPECT_DOUBLE_EQ(m.home_geo.lon_deg, kDatumLon);
  ASSERT_EQ(m.tasks.size(), 3u);  // the home feature is not a task
  EXPECT_EQ(m.tasks[0].id, "a");
  EXPECT_EQ(m.tasks[1].id, "b");
  EXPECT_EQ(m.tasks[2].kind, TaskKind::kHold);
  EXPECT_DOUBLE_EQ(m.tasks[2].hold_s, 45.0);
  // GeoJSON is [lon, lat]: task a is north-east of home.
  EXPECT_DOUBLE_EQ(m.tasks[0].position.geo.lat_deg, -41.4308);
  EXPECT_DOUBLE_EQ(m.tasks[0].position.geo.lon_deg, 147.1887);
  EXPECT_NEAR(m.tasks[0].position.local.north_m, 26.96, 0.1);
  EXPECT_NEAR(m.tasks[0].position.local.east_m, 17.98, 0.1);
  EXPECT_DOUBLE_EQ(m.vehicles[0].budget_j, 50000.0);
  EXPECT_DOUBLE_EQ(m.environment.wind_from_deg, 180.0);
  EXPECT_FALSE(m.ordered);
}

TEST(GeoJsonMission, SameMissionAsNativeEquivalent) {
  const json native = json::parse(R"({
    "version": 1, "name": "unit-geojson",
    "home": {"lat": -41.431043, "lon": 147.188485},
    "vehicles": [{"id": "asv-1", "vessel": "waverley-asv", "budget_j": 50000}],
    "environment": {"wind": {"speed_mps": 2, "from_deg": 180}},
    "tasks": [
      {"id": "a", "position": {"lat": -41.4308, "lon": 147.1887}, "reward": 3},
      {"id": "b", "position": {"lat": -41.4312, "lon": 147.1881}, "reward": 4},
      {"id": "c", "position": {"lat": -41.4313, "lon": 147.1889}, "reward": 6, "kind": "hold",
       "hold_s": 45}]})");
  EXPECT_EQ(to_json(parse(geojson_mission())), to_json(parse(native)));
}

TEST(GeoJsonMission, RoundTripThroughBothWriters) {
  const Mission m = parse(geojson_mission());
  const json native = to_json(m);
  EXPECT_EQ(to_json(parse(native)), native);
  const json geo = to_geojson(m);
  EXPECT_EQ(geo["type"], "FeatureCollection");
  EXPECT_EQ(geo["features"].size(), 4u);
  EXPECT_EQ(to_json(parse(geo)), native);
}

TEST(GeoJsonMission, FeatureIdAnnotationsAndAltitudeAccepted) {
  json j = geojson_mission();
  auto& a = j["features"][1];
  a["properties"].erase("id");
  a["id"] = 17;  // RFC 7946 feature id, used when properties have none
  a["properties"]["marker-color"] = "#ff0000";
  a["properties"]["x-note"] = "by the jetty";
  a["geometry"]["coordinates"].push_back(0.5);
  j["features"][0]["properties"]["name"] = "basecamp";
  j["bbox"] = {147.18, -41.44, 147.19, -41.43};
  j["crs"] = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:OGC:1.3:CRS84"}}}};
  const Mission m = parse(j);
  EXPECT_EQ(m.tasks[0].id, "17");
}

TEST(GeoJsonMission, OrderedAndPlannerForeignMembers) {
  json j = geojson_mission();
  j["ordered"] = true;
  j["planner"] = {{"mode", "realistic"}, {"seed", 9}};
  const Mission m = parse(j);
  EXPECT_TRUE(m.ordered);
  EXPECT_EQ(m.planner.mode, TrajectoryMode::kRealistic);
  EXPECT_EQ(m.planner.seed, 9u);
}

TEST(GeoJsonMission, DefaultVesselWhenNoVehicles) {
  json j = geojson_mission();
  j.erase("vehicles");
  EXPECT_TRUE(fails_with([&] { parse(j); }, ErrorCode::kMissingField, "/vehicles"));
  MissionParseOptions options;
  options.default_vessel = parse_vessel(default_vessel_resolver()("otter"));
  options.default_budget_j = 1e6;
  const Mission m = parse_mission(j, options);
  ASSERT_EQ(m.vehicles.size(), 1u);
  EXPECT_EQ(m.vehicles[0].vessel.name, "otter");
  EXPECT_DOUBLE_EQ(m.vehicles[0].budget_j, 1e6);
  EXPECT_DOUBLE_EQ(m.vehicles[0].start.local.east_m, 0.0);
}

class BadGeoJsonMission : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadGeoJsonMission, ErrorNamesField) {
  const BadCase& c = GetParam();
  const json doc = geojson_mission().patch(json::parse(c.patch));
  EXPECT_TRUE(fails_with([&] { parse(doc); }, c.code, c.field, c.contains));
}

const BadCase kBadGeoJsonCases[] = {
    {"LatOutOfRange",
     R"([{"op":"replace","path":"/features/3/geometry/coordinates/1","value":-95}])",
     ErrorCode::kInvalidField, "/features/3/geometry/coordinates/1",
     "expected a number in [-90, 90]"},
    {"LonWrongType",
     R"([{"op":"replace","path":"/features/2/geometry/coordinates/0","value":"147.1"}])",
     ErrorCode::kInvalidField, "/features/2/geometry/coordinates/0", "[-180, 180]"},
    {"FarFromHome",
     R"([{"op":"replace","path":"/features/1/geometry/coordinates/1","value":-42.5}])",
     ErrorCode::kInvalidField, "/features/1/geometry/coordinates", "km from the mission home"},
    {"OneCoordinate", R"([{"op":"remove","path":"/features/1/geometry/coordinates/1"}])",
     ErrorCode::kInvalidField, "/features/1/geometry/coordinates", "[longitude, latitude]"},
    {"NotAPoint",
     R"([{"op":"replace","path":"/features/2/geometry","value":
       {"type":"LineString","coordinates":[[147.1,-41.4],[147.2,-41.5]]}}])",
     ErrorCode::kInvalidField, "/features/2/geometry/type", "expected \"Point\""},
    {"NullGeometry", R"([{"op":"replace","path":"/features/2/geometry","value":null}])",
     ErrorCode::kInvalidField, "/features/2/geometry", "got null"},
    {"NotAFeature", R"([{"op":"replace","path":"/features/1/type","value":"Point"}])",
     ErrorCode::kInvalidField, "/features/1/type", "expected \"Feature\""},
    {"NoHome", R"([{"op":"remove","path":"/features/0"}])", ErrorCode::kMissingField, "/features",
     "\"home\": true"},
    {"HomeFalseIsNoHome", R"([{"op":"replace","path":"/features/0/properties/home","value":false},
       {"op":"add","path":"/features/0/properties/id","value":"h"},
       {"op":"add","path":"/features/0/properties/reward","value":1}])",
     ErrorCode::kMissingField, "/features", "\"home\": true"},
    {"TwoHomes", R"([{"op":"add","path":"/features/2/properties/home","value":true}])",
     ErrorCode::kInvalidField, "/features/2/properties/home",
     "a second home feature (the first is /features/0)"},
    {"HomeNotBool", R"([{"op":"replace","path":"/features/0/properties/home","value":"yes"}])",
     ErrorCode::kInvalidField, "/features/0/properties/home", "true or false"},
    {"HomeWithReward", R"([{"op":"add","path":"/features/0/properties/reward","value":2}])",
     ErrorCode::kInvalidField, "/features/0/properties/reward", "not a task"},
    {"HomeWithOtherId", R"([{"op":"add","path":"/features/0/properties/id","value":"base"}])",
     ErrorCode::kInvalidField, "/features/0/properties/id", "must be \"home\""},
    {"MissingReward", R"([{"op":"remove","path":"/features/2/properties/reward"}])",
     ErrorCode::kMissingField, "/features/2/properties/reward", "missing"},
    {"MissingId", R"([{"op":"remove","path":"/features/2/properties/id"}])",
     ErrorCode::kMissingField, "/features/2/properties/id", "missing"},
    {"FeatureIdDisagrees", R"([{"op":"add","path":"/features/2/id","value":"z"}])",
     ErrorCode::kInvalidField, "/features/2/id", "differs from properties.id \"b\""},
    {"DuplicateTaskId", R"([{"op":"replace","path":"/features/3/properties/id","value":"a"}])",
     ErrorCode::kInvalidField, "/features/3/properties/id", "duplicate task id \"a\""},
    {"HoldWithoutHoldS", R"([{"op":"remove","path":"/features/3/properties/hold_s"}])",
     ErrorCode::kMissingField, "/features/3/properties/hold_s", "missing"},
    {"HoldSZero", R"([{"op":"replace","path":"/features/3/properties/hold_s","value":0}])",
     ErrorCode::kInvalidField, "/features/3/properties/hold_s", "positive"},
    {"UnknownPropertyWithSuggestion",
     R"([{"op":"add","path":"/features/1/properties/kinds","value":"hold"}])",
     ErrorCode::kInvalidField, "/features/1/properties/kinds", "did you mean \"kind\""},
    {"UnknownTopLevel", R"([{"op":"add","path":"/vehicle","value":[]}])", ErrorCode::kInvalidField,
     "/vehicle", "did you mean \"vehicles\""},
    {"NonWgs84Crs", R"([{"op":"add","path":"/crs","value":
       {"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::28355"}}}])",
     ErrorCode::kUnsupported, "/crs", "WGS-84"},
    {"VehicleBothBudgets", R"([{"op":"add","path":"/vehicles/0/reserve_fraction","value":0.3}])",
     ErrorCode::kInvalidField, "/vehicles/0/reserve_fraction", "mutually exclusive"},
    {"EnvironmentUnknownKey", R"([{"op":"add","path":"/environment/waves","value":1}])",
     ErrorCode::kInvalidField, "/environment/waves", "unknown field"},
    {"FeaturesNotArray", R"([{"op":"replace","path":"/features","value":{}}])",
     ErrorCode::kInvalidField, "/features", "expected an array"},
    {"PropertiesNull", R"([{"op":"replace","path":"/features/1/properties","value":null}])",
     ErrorCode::kInvalidField, "/features/1/properties", "expected an object, got null"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadGeoJsonMission, ::testing::ValuesIn(kBadGeoJsonCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace waverley::protocol::test
