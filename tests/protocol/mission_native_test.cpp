// The native mission format: values, defaults, budgets, round trip and field-naming errors.
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::protocol::test {
namespace {

constexpr double kAsvCapacity = 302400.0;

TEST(NativeMission, ParsesValues) {
  const Mission m = parse(native_mission());
  EXPECT_EQ(m.version, 1);
  EXPECT_EQ(m.name, "unit");
  EXPECT_DOUBLE_EQ(m.home_geo.lat_deg, kDatumLat);
  EXPECT_FALSE(m.ordered);
  ASSERT_EQ(m.tasks.size(), 2u);

  const Task& a = m.tasks[0];
  EXPECT_EQ(a.id, "a");
  EXPECT_EQ(a.kind, TaskKind::kWaypoint);
  EXPECT_DOUBLE_EQ(a.reward, 3.0);
  // 0.000243 deg north (27 m) and 0.000215 deg east (18 m) of home.
  EXPECT_NEAR(a.position.local.north_m, 26.96, 0.1);
  EXPECT_NEAR(a.position.local.east_m, 17.98, 0.1);

  const Task& b = m.tasks[1];
  EXPECT_EQ(b.kind, TaskKind::kHold);
  EXPECT_DOUBLE_EQ(b.hold_s, 30.0);
  EXPECT_DOUBLE_EQ(b.position.local.east_m, 10.0);
  EXPECT_DOUBLE_EQ(b.position.local.north_m, -5.0);
  EXPECT_LT(b.position.geo.lat_deg, kDatumLat);  // south of home
  EXPECT_GT(b.position.geo.lon_deg, kDatumLon);  // east of home

  ASSERT_EQ(m.vehicles.size(), 1u);
  const Vehicle& v = m.vehicles[0];
  EXPECT_EQ(v.id, "asv-1");
  EXPECT_EQ(v.vessel_ref, "waverley-asv");
  EXPECT_EQ(v.vessel.name, "waverley-asv");
  EXPECT_DOUBLE_EQ(v.budget_j, 100000.0);
  EXPECT_FALSE(v.reserve_fraction);
  EXPECT_DOUBLE_EQ(v.start.local.east_m, 0.0);  // defaults to home
  EXPECT_DOUBLE_EQ(v.speed_mps(), 0.7);

  EXPECT_DOUBLE_EQ(m.environment.wind_speed_mps, 3.0);
  EXPECT_DOUBLE_EQ(m.environment.wind_from_deg, 270.0);
  EXPECT_DOUBLE_EQ(m.environment.gust_mps, 1.0);
  EXPECT_DOUBLE_EQ(m.environment.current_to_deg, 90.0);
  EXPECT_DOUBLE_EQ(m.environment.wind_speed_sigma, Environment{}.wind_speed_sigma);

  EXPECT_EQ(m.planner.mode, TrajectoryMode::kRealistic);
  EXPECT_EQ(m.planner.samples, 2000);
  EXPECT_EQ(m.planner.scenarios, 500);
  EXPECT_EQ(m.planner.seed, 42u);
  EXPECT_EQ(m.planner.risk.mode, RiskMode::kScenarios);
  EXPECT_DOUBLE_EQ(m.planner.risk.alpha, 0.1);
  EXPECT_DOUBLE_EQ(m.planner.delta_t, 0.5);
  EXPECT_DOUBLE_EQ(m.planner.delta_p, PlannerOptions{}.delta_p);
  EXPECT_EQ(m.planner.fill_attempts, PlannerOptions{}.fill_attempts);
}

TEST(NativeMission, FillAttemptsRoundTrip) {
  json j = native_mission();
  j["planner"]["fill_attempts"] = 0;
  const Mission m = parse(j);
  EXPECT_EQ(m.planner.fill_attempts, 0);
  EXPECT_EQ(parse(to_json(m)).planner.fill_attempts, 0);
}

TEST(NativeMission, SupervisorChecksAndTheRunningOutBoundRoundTrip) {
  json j = native_mission();
  Mission m = parse(j);
  EXPECT_EQ(m.planner.checks, SupervisorChecks::kBelief);  // the defaults
  EXPECT_DOUBLE_EQ(m.planner.risk.run_out_alpha, 0.001);
  EXPECT_DOUBLE_EQ(m.planner.delta_r, 0.99);
  j["planner"]["checks"] = "paper";
  j["planner"]["delta_r"] = 0.95;
  j["planner"]["risk"]["run_out_alpha"] = -1;
  m = parse(j);
  EXPECT_EQ(m.planner.checks, SupervisorChecks::kPaper);
  EXPECT_DOUBLE_EQ(m.planner.delta_r, 0.95);
  EXPECT_DOUBLE_EQ(m.planner.risk.run_out_alpha, -1.0);
  const Mission back = parse(to_json(m));
  EXPECT_EQ(back.planner.checks, SupervisorChecks::kPaper);
  EXPECT_DOUBLE_EQ(back.planner.delta_r, 0.95);
  EXPECT_DOUBLE_EQ(back.planner.risk.run_out_alpha, -1.0);
  // A bound of 0 is no bound anyone can keep: say so, naming the field.
  j["planner"]["risk"]["run_out_alpha"] = 0;
  EXPECT_TRUE(fails_with([&] { parse(j); }, ErrorCode::kInvalidField, "/planner/risk/run_out_alpha",
                         "(0, 1)"));
  j["planner"]["risk"]["run_out_alpha"] = 0.001;
  j["planner"]["checks"] = "hunch";
  EXPECT_TRUE(fails_with([&] { parse(j); }, ErrorCode::kInvalidField, "/planner/checks"));
}

TEST(NativeMission, ReserveFractionGivesBudget) {
  json j = native_mission();
  j["vehicles"][0].erase("budget_j");
  j["vehicles"][0]["reserve_fraction"] = 0.25;
  const Mission m = parse(j);
  EXPECT_DOUBLE_EQ(m.vehicles[0].budget_j, kAsvCapacity * (1 - 0.25));
  EXPECT_DOUBLE_EQ(*m.vehicles[0].reserve_fraction, 0.25);
  // The reserve survives the round trip (the budget follows the battery, not a number).
  EXPECT_EQ(to_json(m)["vehicles"][0]["reserve_fraction"], 0.25);
  EXPECT_FALSE(to_json(m)["vehicles"][0].contains("budget_j"));
}

TEST(NativeMission, StateOfChargeScalesTheBatteryTheBudgetIsOf) {
  json j = native_mission();
  j["vehicles"][0].erase("budget_j");
  j["vehicles"][0]["reserve_fraction"] = 0.1;
  j["vehicles"][0]["state_of_charge"] = 0.25;
  const Mission m = parse(j);
  EXPECT_DOUBLE_EQ(m.vehicles[0].state_of_charge, 0.25);
  EXPECT_DOUBLE_EQ(m.vehicles[0].launch_energy_j(), 0.25 * kAsvCapacity);
  EXPECT_DOUBLE_EQ(m.vehicles[0].budget_j, 0.25 * kAsvCapacity * 0.9);
  EXPECT_DOUBLE_EQ(parse(to_json(m)).vehicles[0].state_of_charge, 0.25);
  // A full battery is the default and is not written.
  EXPECT_FALSE(to_json(parse(native_mission()))["vehicles"][0].contains("state_of_charge"));
}

TEST(NativeMission, StartAndCruiseSpeed) {
  json j = native_mission();
  j["vehicles"][0]["start"] = {{"east_m", -3.0}, {"north_m", 4.0}};
  j["vehicles"][0]["cruise_speed_mps"] = 0.9;
  const Mission m = parse(j);
  EXPECT_DOUBLE_EQ(m.vehicles[0].start.local.north_m, 4.0);
  EXPECT_DOUBLE_EQ(m.vehicles[0].speed_mps(), 0.9);
}

TEST(NativeMission, RoundTrip) {
  const Mission m = parse(native_mission());
  const json written = to_json(m);
  const Mission again = parse(written);
  EXPECT_EQ(to_json(again), written);
  ASSERT_EQ(again.tasks.size(), m.tasks.size());
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    EXPECT_EQ(again.tasks[i].id, m.tasks[i].id);
    EXPECT_DOUBLE_EQ(again.tasks[i].position.geo.lat_deg, m.tasks[i].position.geo.lat_deg);
    EXPECT_NEAR(again.tasks[i].position.local.east_m, m.tasks[i].position.local.east_m, 1e-6);
    EXPECT_NEAR(again.tasks[i].position.local.north_m, m.tasks[i].position.local.north_m, 1e-6);
  }
  // The vessel is written inline, so the written mission needs no resolver.
  EXPECT_TRUE(written["vehicles"][0]["vessel"].is_object());
  EXPECT_EQ(again.vehicles[0].vessel_ref, "waverley-asv");
  EXPECT_EQ(to_json(again.vehicles[0].vessel), to_json(m.vehicles[0].vessel));
  EXPECT_EQ(again.planner.seed, 42u);
  EXPECT_EQ(again.planner.risk.mode, RiskMode::kScenarios);
}

TEST(NativeMission, DefaultVesselWhenNoVehicles) {
  json j = native_mission();
  j.erase("vehicles");
  EXPECT_TRUE(
      fails_with([&] { parse(j); }, ErrorCode::kMissingField, "/vehicles", "no default vessel"));
  MissionParseOptions options;
  options.default_vessel = parse_vessel(default_vessel_resolver()("waverley-asv"));
  const Mission m = parse_mission(j, options);
  ASSERT_EQ(m.vehicles.size(), 1u);
  EXPECT_EQ(m.vehicles[0].id, "vehicle-1");
  EXPECT_DOUBLE_EQ(m.vehicles[0].budget_j, 0.8 * kAsvCapacity);
  options.default_budget_j = 12345.0;
  EXPECT_DOUBLE_EQ(parse_mission(j, options).vehicles[0].budget_j, 12345.0);
}

// Each case breaks one thing in the valid document; the error must name that field.

class BadNativeMission : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadNativeMission, ErrorNamesField) {
  const BadCase& c = GetParam();
  const json doc = native_mission().patch(json::parse(c.patch));
  EXPECT_TRUE(fails_with([&] { parse(doc); }, c.code, c.field, c.contains));
}

const BadCase kBadNativeCases[] = {
    {"LatWrongType", R"([{"op":"replace","path":"/tasks/0/position/lat","value":"-41.43"}])",
     ErrorCode::kInvalidField, "/tasks/0/position/lat", "expected a number in [-90, 90]"},
    {"LatOutOfRange", R"([{"op":"replace","path":"/tasks/0/position/lat","value":-91}])",
     ErrorCode::kInvalidField, "/tasks/0/position/lat", "expected a number in [-90, 90]"},
    {"LonOutOfRange", R"([{"op":"replace","path":"/home/lon","value":180.5}])",
     ErrorCode::kInvalidField, "/home/lon", "[-180, 180]"},
    {"MissingReward", R"([{"op":"remove","path":"/tasks/1/reward"}])", ErrorCode::kMissingField,
     "/tasks/1/reward", "missing"},
    {"NegativeReward", R"([{"op":"replace","path":"/tasks/0/reward","value":-1}])",
     ErrorCode::kInvalidField, "/tasks/0/reward", ">= 0"},
    {"DuplicateTaskId", R"([{"op":"replace","path":"/tasks/1/id","value":"a"}])",
     ErrorCode::kInvalidField, "/tasks/1/id", "duplicate task id \"a\""},
    {"HomeIdReserved", R"([{"op":"replace","path":"/tasks/0/id","value":"home"}])",
     ErrorCode::kInvalidField, "/tasks/0/id", "reserved"},
    {"HoldWithoutHoldS", R"([{"op":"remove","path":"/tasks/1/hold_s"}])", ErrorCode::kMissingField,
     "/tasks/1/hold_s", "missing"},
    {"HoldSOnWaypoint", R"([{"op":"add","path":"/tasks/0/hold_s","value":10}])",
     ErrorCode::kInvalidField, "/tasks/0/hold_s", "only allowed for kind \"hold\""},
    {"UnknownKind", R"([{"op":"add","path":"/tasks/0/kind","value":"loiter"}])",
     ErrorCode::kInvalidField, "/tasks/0/kind", "expected one of \"waypoint\", \"hold\""},
    {"UnknownTaskKey", R"([{"op":"add","path":"/tasks/0/knd","value":"hold"}])",
     ErrorCode::kInvalidField, "/tasks/0/knd", "did you mean \"kind\""},
    {"UnknownTopLevelKey", R"([{"op":"add","path":"/planer","value":{}}])",
     ErrorCode::kInvalidField, "/planer", "did you mean \"planner\""},
    {"MisspeltTasks", R"([{"op":"move","from":"/tasks","path":"/taks"}])", ErrorCode::kMissingField,
     "/tasks", "is \"taks\" a misspelling?"},
    {"BudgetAndReserve", R"([{"op":"add","path":"/vehicles/0/reserve_fraction","value":0.2}])",
     ErrorCode::kInvalidField, "/vehicles/0/reserve_fraction", "mutually exclusive"},
    {"NoBudget", R"([{"op":"remove","path":"/vehicles/0/budget_j"}])", ErrorCode::kMissingField,
     "/vehicles/0/budget_j", "reserve_fraction"},
    {"BudgetOverCapacity", R"([{"op":"replace","path":"/vehicles/0/budget_j","value":400000}])",
     ErrorCode::kInvalidField, "/vehicles/0/budget_j", "battery capacity (302400 J)"},
    {"StateOfChargeZero", R"([{"op":"add","path":"/vehicles/0/state_of_charge","value":0}])",
     ErrorCode::kInvalidField, "/vehicles/0/state_of_charge", "(0, 1]"},
    {"BudgetOverChargedEnergy",
     R"([{"op":"add","path":"/vehicles/0/state_of_charge","value":0.01}])",
     ErrorCode::kInvalidField, "/vehicles/0/budget_j", "3024 J at the state of charge"},
    {"ReserveOne", R"([{"op":"replace","path":"/vehicles/0","value":
       {"id":"v","vessel":"waverley-asv","reserve_fraction":1.0}}])",
     ErrorCode::kInvalidField, "/vehicles/0/reserve_fraction", "[0, 1)"},
    {"UnknownVessel", R"([{"op":"replace","path":"/vehicles/0/vessel","value":"waverly-asv"}])",
     ErrorCode::kNotFound, "/vehicles/0/vessel", "unknown vessel \"waverly-asv\""},
    {"InlineVesselError", R"([{"op":"replace","path":"/vehicles/0/vessel","value":{"name":"x"}}])",
     ErrorCode::kMissingField, "/vehicles/0/vessel/hull", "missing"},
    {"VesselWrongType", R"([{"op":"replace","path":"/vehicles/0/vessel","value":3}])",
     ErrorCode::kInvalidField, "/vehicles/0/vessel", "vessel name"},
    {"DuplicateVehicle", R"([{"op":"add","path":"/vehicles/1","value":
       {"id":"asv-1","vessel":"waverley-asv","budget_j":1000}}])",
     ErrorCode::kInvalidField, "/vehicles/1/id", "duplicate vehicle id"},
    {"CruiseTooFast", R"([{"op":"add","path":"/vehicles/0/cruise_speed_mps","value":3}])",
     ErrorCode::kInvalidField, "/vehicles/0/cruise_speed_mps", "[0.1, 1.5]"},
    {"BothPositionForms", R"([{"op":"add","path":"/tasks/1/position/lat","value":-41.4}])",
     ErrorCode::kInvalidField, "/tasks/1/position", "not both"},
    {"TaskFarFromHome", R"([{"op":"replace","path":"/tasks/0/position/lon","value":148.5}])",
     ErrorCode::kInvalidField, "/tasks/0/position", "km from the mission home"},
    {"LocalTaskFarFromHome", R"([{"op":"replace","path":"/tasks/1/position/east_m","value":2e5}])",
     ErrorCode::kInvalidField, "/tasks/1/position", "within 100 km"},
    {"VersionTwo", R"([{"op":"replace","path":"/version","value":2}])", ErrorCode::kUnsupported,
     "/version", "version 1"},
    {"NoVersion", R"([{"op":"remove","path":"/version"}])", ErrorCode::kMissingField, "/version",
     "missing"},
    {"OrderedNotBool", R"([{"op":"add","path":"/ordered","value":"yes"}])",
     ErrorCode::kInvalidField, "/ordered", "true or false"},
    {"WindFromOutOfRange", R"([{"op":"replace","path":"/environment/wind/from_deg","value":400}])",
     ErrorCode::kInvalidField, "/environment/wind/from_deg", "[0, 360]"},
    {"UnknownEnvironmentKey", R"([{"op":"add","path":"/environment/wind/gust_ms","value":1}])",
     ErrorCode::kInvalidField, "/environment/wind/gust_ms", "did you mean \"gust_mps\""},
    {"ScenariosOverSamples", R"([{"op":"replace","path":"/planner/scenarios","value":5000}])",
     ErrorCode::kInvalidField, "/planner/scenarios", "[1, 2000]"},
    {"NegativeFillAttempts", R"([{"op":"add","path":"/planner/fill_attempts","value":-1}])",
     ErrorCode::kInvalidField, "/planner/fill_attempts", "[0, 1000]"},
    {"UnknownPlannerMode", R"([{"op":"replace","path":"/planner/mode","value":"fast"}])",
     ErrorCode::kInvalidField, "/planner/mode", "\"paper\", \"realistic\""},
    {"TasksNotArray", R"([{"op":"replace","path":"/tasks","value":{}}])", ErrorCode::kInvalidField,
     "/tasks", "expected an array, got object"},
    {"GeoJsonTypeOtherThanCollection", R"([{"op":"add","path":"/type","value":"Feature"}])",
     ErrorCode::kInvalidField, "/type", "FeatureCollection"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadNativeMission, ::testing::ValuesIn(kBadNativeCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(NativeMission, RootMustBeObject) {
  EXPECT_TRUE(fails_with([] { parse(json::array()); }, ErrorCode::kInvalidField, "",
                         "expected an object, got array"));
}

}  // namespace
}  // namespace waverley::protocol::test
