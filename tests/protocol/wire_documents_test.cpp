// The typed wire documents (events, telemetry, replan request, commands, plan): each writer's
// output is what its reader accepts, with the same values, and bad documents name their field.
#include "protocol_test_support.hpp"

#include "waverley/protocol/command.hpp"
#include "waverley/protocol/events.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/protocol/replan.hpp"
#include "waverley/protocol/telemetry.hpp"

#include <cmath>
#include <functional>
#include <limits>

namespace waverley::protocol::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Mission two_task_mission() {
  Mission m;
  m.home_geo = {kDatumLat, kDatumLon};
  for (const char* id : {"a", "b"}) {
    Task t;
    t.id = id;
    m.tasks.push_back(t);
  }
  return m;
}

TEST(EventKinds, EveryNameReadsBackAndUnknownNamesAreNotKinds) {
  int kinds = 0;
  for (int k = 0; k <= static_cast<int>(EventKind::kStopped); ++k, ++kinds) {
    const auto kind = static_cast<EventKind>(k);
    EXPECT_NE(event_name(kind), "unknown");
    EXPECT_EQ(core::parse<EventKind>(event_name(kind)), kind) << event_name(kind);
  }
  EXPECT_EQ(kinds, 17);
  EXPECT_FALSE(core::parse<EventKind>("task_exploded").has_value());
  const json e = event_json(EventKind::kTaskDone, {{"task", "a"}, {"kind", "spoof"}});
  EXPECT_EQ(e["kind"], "task_done");
  EXPECT_EQ(e["task"], "a");
}

TEST(TelemetryDocument, WrittenSampleIsAcceptedWithItsValues) {
  TelemetrySample s;
  s.t = 1.7e9 + 0.25;
  s.pose = TelemetrySample::Pose{3.5, -4.0, kDatumLat, kDatumLon, 271.0, 1.2};
  s.energy_j = 1234.5;
  s.power_w = 61.0;
  s.survival_b = 0.99;
  s.survival_p = kNaN;  // not evaluated: null
  s.survival_t = 0.5;
  s.mode = "transit";
  s.task = "a";
  s.voltage_v = 24.6;
  s.forecast = TelemetrySample::Forecast{30.0, 2500.0, 2200.0, 2900.0};
  s.belief = TelemetrySample::Belief{30000.0, 27000.0, 34000.0, 9000.0, 0.999, 0.97,
                                     40.5,    1.08,    45000.0, 1500.0, 0.16};
  s.events = {event_json(EventKind::kHoldStarted, {{"task", "a"}, {"hold_s", 20.0}})};
  const std::vector<TelemetryRecord> read = parse_telemetry_batch({{"samples", {to_json(s)}}});
  ASSERT_EQ(read.size(), 1u);
  const json& j = read[0].json;
  EXPECT_DOUBLE_EQ(read[0].t, s.t);
  EXPECT_DOUBLE_EQ(j["x"], 3.5);
  EXPECT_DOUBLE_EQ(j["heading_deg"], 271.0);
  EXPECT_TRUE(j["survival"]["p"].is_null());
  EXPECT_DOUBLE_EQ(j["survival"]["t"], 0.5);
  EXPECT_EQ(j["task"], "a");
  EXPECT_DOUBLE_EQ(j["voltage_v"], 24.6);
  EXPECT_DOUBLE_EQ(j["forecast"]["energy_j"], 2500.0);
  EXPECT_DOUBLE_EQ(j["forecast"]["high_j"], 2900.0);
  EXPECT_DOUBLE_EQ(j["belief"]["remaining_j"], 30000.0);
  EXPECT_DOUBLE_EQ(j["belief"]["p_home"], 0.999);
  EXPECT_DOUBLE_EQ(j["belief"]["scale"], 1.08);
  EXPECT_DOUBLE_EQ(j["belief"]["soc"], 0.16);
  ASSERT_EQ(read[0].events.size(), 1u);
  EXPECT_EQ(read[0].events[0]["kind"], "hold_started");
}

TEST(TelemetryDocument, BeliefIsCheckedFieldByField) {
  TelemetrySample s;
  s.t = 10.0;
  s.belief = TelemetrySample::Belief{30000.0, 27000.0, 34000.0, 9000.0, 0.999, 0.97,
                                     40.5,    1.08,    45000.0, 1500.0, 0.16};
  json j = to_json(s);
  j["belief"]["p_home"] = 1.5;
  EXPECT_TRUE(fails_with(
      [&] {
        parse_telemetry_batch({{"samples", {j}}});
      },
      ErrorCode::kInvalidField, "/samples/0/belief/p_home"));
  j = to_json(s);
  j["belief"]["low_j"] = 40000.0;  // above high_j
  EXPECT_TRUE(fails_with(
      [&] {
        parse_telemetry_batch({{"samples", {j}}});
      },
      ErrorCode::kInvalidField, "/samples/0/belief/low_j", "<= high_j"));
  j = to_json(s);
  j["belief"].erase("ess");
  EXPECT_TRUE(fails_with(
      [&] {
        parse_telemetry_batch({{"samples", {j}}});
      },
      ErrorCode::kMissingField, "/samples/0/belief/ess"));
  j = to_json(s);
  j["belief"] = nullptr;  // none: accepted
  EXPECT_TRUE(parse_telemetry_batch({{"samples", {j}}})[0].json["belief"].is_null());
}

TEST(TelemetryDocument, SampleWithoutPoseOrTaskHasNeither) {
  TelemetrySample s;
  s.t = 10.0;
  s.mode = "starting";
  const json j = to_json(s);
  EXPECT_FALSE(j.contains("x"));
  EXPECT_FALSE(j.contains("lat"));
  EXPECT_FALSE(j.contains("voltage_v"));  // not measured yet
  EXPECT_FALSE(j.contains("forecast"));
  EXPECT_TRUE(j["task"].is_null());
  EXPECT_EQ(parse_telemetry_batch({{"samples", {j}}}).size(), 1u);
}

TEST(TelemetryDocument, TooManyEventsInASampleIsTooLarge) {
  TelemetrySample s;
  s.t = 1.0;
  s.events.assign(kMaxEventsPerSample + 1, event_json(EventKind::kResumed));
  EXPECT_TRUE(fails_with(
      [&] {
        parse_telemetry_batch({{"samples", {to_json(s)}}});
      },
      ErrorCode::kTooLarge, "/samples/0/events"));
}

TEST(ReplanRequestDocument, RoundTripsLocalAndGeoLocations) {
  const Mission m = two_task_mission();
  ReplanRequest r;
  r.request_id = "asv-1-9";
  r.plan_version = 3;
  r.completed = {"a"};
  r.skipped = {"b"};
  r.task_energies_j = {{"a", 812.5}};
  r.location_local = {12.0, -3.0};
  r.energy_consumed_j = 5000.0;
  ReplanRequest back = parse_replan_request(to_json(r), m);
  EXPECT_EQ(back.request_id, r.request_id);
  EXPECT_EQ(back.plan_version, 3);
  EXPECT_EQ(back.completed, r.completed);
  EXPECT_EQ(back.skipped, r.skipped);
  EXPECT_EQ(back.task_energies_j, r.task_energies_j);
  EXPECT_FALSE(back.location_geo.has_value());
  EXPECT_DOUBLE_EQ(back.location_local.east_m, 12.0);
  EXPECT_DOUBLE_EQ(back.energy_consumed_j, 5000.0);

  r.location_geo = LatLon{kDatumLat + 1e-4, kDatumLon};
  back = parse_replan_request(to_json(r), m);
  ASSERT_TRUE(back.location_geo.has_value());
  EXPECT_DOUBLE_EQ(back.location_geo->lat_deg, kDatumLat + 1e-4);
  EXPECT_FALSE(back.belief.has_value());
}

TEST(ReplanRequestDocument, CarriesWhatTheVehicleLearned) {
  const Mission m = two_task_mission();
  ReplanRequest r;
  r.request_id = "asv-1-10";
  r.plan_version = 1;
  VehicleBelief b;
  b.energy_scale = 1.3;
  b.energy_scale_std = 0.1;
  b.worlds = {{2, {0.75, 1.25, 0.05}}, {9, {0.25, 1.5, 0.1}}};
  b.usable_j = 42000.0;
  b.usable_std_j = 900.0;
  b.wind = MeasuredWind{0.5, 6.5, 2.25, 95.0};
  r.belief = b;
  const ReplanRequest back = parse_replan_request(to_json(r), m);
  ASSERT_TRUE(back.belief.has_value());
  EXPECT_DOUBLE_EQ(back.belief->energy_scale, 1.3);
  ASSERT_EQ(back.belief->worlds.size(), 2u);
  EXPECT_DOUBLE_EQ(back.belief->worlds.at(9).weight, 0.25);
  EXPECT_DOUBLE_EQ(back.belief->worlds.at(9).scale, 1.5);
  EXPECT_DOUBLE_EQ(back.belief->worlds.at(2).scale_std, 0.05);
  EXPECT_DOUBLE_EQ(*back.belief->usable_j, 42000.0);
  ASSERT_TRUE(back.belief->wind.has_value());
  EXPECT_DOUBLE_EQ(back.belief->wind->north_mps, 6.5);
  EXPECT_DOUBLE_EQ(back.belief->wind->seconds, 95.0);
  // Bad beliefs name the field.
  json j = to_json(r);
  j["belief"]["energy_scale"] = 0.0;
  EXPECT_TRUE(fails_with([&] { parse_replan_request(j, m); }, ErrorCode::kInvalidField,
                         "/belief/energy_scale"));
  j = to_json(r);
  j["belief"]["worlds"]["weight"] = {0.0, 0.0};
  EXPECT_TRUE(fails_with([&] { parse_replan_request(j, m); }, ErrorCode::kInvalidField,
                         "/belief/worlds/weight", "> 0"));
  j = to_json(r);
  j["belief"]["worlds"]["scale"] = {1.0};
  EXPECT_TRUE(fails_with([&] { parse_replan_request(j, m); }, ErrorCode::kInvalidField,
                         "/belief/worlds/scale", "one per world"));
  j = to_json(r);
  j["belief"]["wind"].erase("seconds");
  EXPECT_TRUE(fails_with([&] { parse_replan_request(j, m); }, ErrorCode::kMissingField,
                         "/belief/wind/seconds"));
}

TEST(ReplanRequestDocument, ErrorsNameTheField) {
  const Mission m = two_task_mission();
  ReplanRequest r;
  r.request_id = "x";
  r.plan_version = 1;
  r.completed = {"a"};
  r.skipped = {"a"};
  EXPECT_TRUE(fails_with([&] { parse_replan_request(to_json(r), m); }, ErrorCode::kInvalidField,
                         "/skipped/0", "listed twice"));
  r.skipped = {};
  r.location_local = {kMaxReplanDistanceKm * 1000.0 + 1.0, 0.0};
  EXPECT_TRUE(fails_with([&] { parse_replan_request(to_json(r), m); }, ErrorCode::kInvalidField,
                         "/location", "km from the mission home"));
}

TEST(CommandDocument, GotoGetsBothTargetPairsAndReadsBackTyped) {
  const LatLon home{kDatumLat, kDatumLon};
  json stored =
      parse_command({{"command", "goto"}, {"x", 30.0}, {"y", -40.0}, {"hold_s", 15}}, home);
  EXPECT_TRUE(stored.contains("lat"));
  stored["seq"] = 7;
  const ReceivedCommand c = read_command(stored);
  EXPECT_EQ(c.seq, 7);
  ASSERT_TRUE(c.command.has_value());
  EXPECT_EQ(c.command->kind, CommandKind::kGoto);
  EXPECT_DOUBLE_EQ(c.command->target_local.east_m, 30.0);
  EXPECT_DOUBLE_EQ(c.command->hold_s, 15.0);
  EXPECT_NEAR(c.command->target_geo.lat_deg, stored["lat"].get<double>(), 1e-12);
}

TEST(CommandDocument, UnknownCommandsAreReportedNotFailed) {
  const ReceivedCommand c = read_command({{"seq", 2}, {"command", "dance"}});
  EXPECT_EQ(c.name, "dance");
  EXPECT_FALSE(c.command.has_value());
  EXPECT_TRUE(fails_with(
      [] {
        parse_command({{"command", "pause"}, {"x", 1.0}}, {0.0, 0.0});
      },
      ErrorCode::kInvalidField, "/x", "only goto"));
}

VehiclePlan replanned_part() {
  VehiclePlan v;
  v.vehicle = "asv-1";
  v.budget_j = 9000.0;
  v.tasks = {"b"};
  v.stops = {{"b", {{kDatumLat, kDatumLon}, {5.0, 6.0}}, 2.0, TaskKind::kHold, 30.0}};
  v.legs = {PlannedLeg::of("location", "b", 100.0, 10.0), PlannedLeg::of("b", "home", 90.0, 9.0)};
  v.legs[0].p05_j = 80.0;
  v.legs[0].p50_j = 99.0;
  v.legs[0].p95_j = 120.0;
  v.supervisor.battery_capacity_j = 302400.0;
  v.supervisor.battery_capacity_std_j = 275.0;
  v.supervisor.limit_voltage_v = 10.2;
  v.supervisor.state_of_charge = 0.4;
  v.supervisor.usable_j = 110000.0;
  v.supervisor.usable_std_j = 110.0;
  v.supervisor.delta_b = 0.5;
  v.supervisor.delta_p = 0.85;
  v.supervisor.delta_t = -1.0;
  v.supervisor.delta_r = 0.99;
  v.replan_basis_j = 8000.0;
  v.reward = 2.0;
  v.energy_mean_j = 190.0;
  v.energy_std_j = 13.5;
  v.p_exceed_gaussian = 0.01;
  v.p_exceed_scenarios = kNaN;  // no scenarios: null
  v.evaluation = "route_flights";
  v.route_scenarios = 64;
  v.energy_p05_j = 150.0;
  v.energy_p50_j = 188.0;
  v.energy_p95_j = kNaN;
  v.duration_mean_s = 61.0;
  v.cruise_speed_mps = 1.2;
  v.p_run_out = 2e-4;
  v.worlds.index = {0, 3, 7};
  v.worlds.wind_east_mps = {1.5, 2.0, -0.5};
  v.worlds.wind_north_mps = {0.0, 0.25, 3.0};
  v.worlds.leg_j = {{100.5, 98.0, 110.25}, {90.0, 88.5, 95.0}};
  v.worlds.leg_s = {{30.0, 29.5, 31.25}, {25.0, 24.0, 26.5}};
  v.worlds.home_j = {{40.0, 39.5, 42.0}, {90.0, 88.5, 95.0}};
  v.replanned = true;
  v.completed = {"a"};
  v.task_energies_j = {{"a", 400.0}};
  v.route_version = 4;
  v.replan_status = SolveStatus::kOptimal;
  return v;
}

TEST(PlanDocument, ReaderIsTheWritersInverse) {
  Plan p;
  p.mission = "m";
  p.status = SolveStatus::kFeasible;
  p.method = "top";
  p.vehicles = {replanned_part()};
  p.reward = 2.0;
  p.reward_available = 3.0;
  p.samples = 20;
  p.scenarios = 16;
  p.timings = {0.5, 0.25, 0.125};
  const json written = to_json(p);
  const Plan back = parse_plan(written);
  EXPECT_EQ(to_json(back), written);
  const VehiclePlan& v = back.vehicles[0];
  EXPECT_TRUE(v.replanned);
  EXPECT_EQ(v.route_version, 4);
  EXPECT_TRUE(std::isnan(v.p_exceed_scenarios));
  EXPECT_TRUE(std::isnan(v.energy_p95_j));
  EXPECT_EQ(v.stops[0].kind, TaskKind::kHold);
}

TEST(PlanDocument, PartsNeverReplannedHaveNoReplanFields) {
  VehiclePlan v = replanned_part();
  v.replanned = false;
  const json j = to_json(v);
  for (const char* key : {"completed", "skipped", "route_version", "replan_status"}) {
    EXPECT_FALSE(j.contains(key)) << key;
  }
  EXPECT_FALSE(parse_vehicle_plan(j).replanned);
}

// The onboard belief weighs the worlds against what the vehicle measures: a document whose
// worlds do not agree with each other or with the route is refused, naming the field.
TEST(PlanDocument, InconsistentWorldsAreRefusedByField) {
  const json good = to_json(replanned_part());
  EXPECT_EQ(parse_vehicle_plan(good).worlds.size(), 3u);
  const auto refused = [&](const std::function<void(json&)>& spoil, const std::string& field,
                           const std::string& words) {
    json j = good;
    spoil(j);
    return fails_with([&] { parse_vehicle_plan(j); }, ErrorCode::kInvalidField, field, words);
  };
  EXPECT_TRUE(refused([](json& j) { j["worlds"]["legs"][1]["energy_j"].erase(2); },
                      "/worlds/legs/1/energy_j", "expected 3 values"));
  EXPECT_TRUE(refused([](json& j) { j["worlds"]["legs"][0]["home_j"][1] = -5.0; },
                      "/worlds/legs/0/home_j/1", ">= 0"));
  EXPECT_TRUE(refused([](json& j) { j["worlds"]["legs"][0]["duration_s"][0] = nullptr; },
                      "/worlds/legs/0/duration_s/0", "number"));
  EXPECT_TRUE(
      refused([](json& j) { j["worlds"]["legs"].erase(1); }, "/worlds/legs", "expected 2 legs"));
  EXPECT_TRUE(
      refused([](json& j) { j["worlds"]["index"][2] = 3; }, "/worlds/index/2", "listed twice"));
  EXPECT_TRUE(refused([](json& j) { j["worlds"]["wind_north_mps"].push_back(1.0); },
                      "/worlds/wind_north_mps", "one per world"));
  EXPECT_TRUE(
      refused([](json& j) { j["worlds"]["legs"][0]["spare"] = 1; }, "/worlds/legs/0/spare", ""));
}

TEST(PlanDocument, TasksMustMatchTheOrderedTasks) {
  json j = to_json(replanned_part());
  j["tasks"] = {"a"};
  EXPECT_TRUE(fails_with([&] { parse_vehicle_plan(j); }, ErrorCode::kInvalidField, "/tasks"));
  j = to_json(replanned_part());
  j["legs"].erase(1);
  EXPECT_TRUE(fails_with([&] { parse_vehicle_plan(j); }, ErrorCode::kInvalidField, "/legs",
                         "expected 2 legs"));
}

}  // namespace
}  // namespace waverley::protocol::test
