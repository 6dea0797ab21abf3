// POST /v1/missions/{id}/vehicles/{vehicle}/replan on a real server: the replan lifecycle, the
// budget mu_Hp - E(k), idempotency on request_id, 409 on stale versions and reused ids, the
// vehicle token's reach, two vehicles replanning at once, a restart on the same database, and a
// table of bad inputs that each get a 4xx naming the field while the server keeps serving.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

namespace waverley::server::testing {
namespace {

nlohmann::json vehicle_plan(const TestServer& server, const std::string& id,
                            const std::string& vehicle) {
  auto r = server.client().Get("/v1/missions/" + id + "/vehicles/" + vehicle + "/plan");
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  return body_json(r);
}

// After the first task of `plan` (a vehicle-plan response): a point a third of the way to the
// second task, with the first leg's expected energy used.
nlohmann::json after_first_task(const nlohmann::json& plan, const std::string& request_id) {
  const nlohmann::json& v = plan["vehicle"];
  const nlohmann::json& a = v["ordered_tasks"].at(0);
  const nlohmann::json& b = v["ordered_tasks"].at(1);
  const double lat = a["lat"].get<double>() + (b["lat"].get<double>() - a["lat"].get<double>()) / 3;
  const double lon = a["lon"].get<double>() + (b["lon"].get<double>() - a["lon"].get<double>()) / 3;
  return {{"request_id", request_id},
          {"plan_version", plan["plan_version"]},
          {"completed", {a["id"]}},
          {"skipped", nlohmann::json::array()},
          {"task_energies", {{a["id"].get<std::string>(), 1234.5}}},
          {"location", {{"lat", lat}, {"lon", lon}}},
          {"energy_consumed_j", v["legs"][0]["mean_j"]}};
}

httplib::Result post_replan(const TestServer& server, const std::string& id,
                            const std::string& vehicle, const std::string& body,
                            const std::string& token = kOperatorToken) {
  return server.client(token).Post("/v1/missions/" + id + "/vehicles/" + vehicle + "/replan", body,
                                   "application/json");
}

int mission_version(const TestServer& server, const std::string& id) {
  auto r = server.client().Get("/v1/missions/" + id);
  return body_json(r)["plan_version"];
}

TEST(ServerReplan, CompletedTaskLeavesTheRouteWhichStartsAtTheLocation) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json before = vehicle_plan(server, id, "asv-1");
  const nlohmann::json other_before = vehicle_plan(server, id, "asv-2")["vehicle"];
  ASSERT_GE(before["vehicle"]["tasks"].size(), 2u) << before.dump();
  const nlohmann::json request = after_first_task(before, "r-1");
  auto r = post_replan(server, id, "asv-1", request.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json j = body_json(r);

  EXPECT_EQ(j["mission"], id);
  EXPECT_EQ(j["plan_version"], 2);
  const nlohmann::json& v = j["vehicle"];
  EXPECT_EQ(v["id"], "asv-1");
  EXPECT_EQ(v["route_version"], 2);
  const std::string first = request["completed"][0];
  for (const auto& t : v["tasks"]) EXPECT_NE(t, first);
  ASSERT_FALSE(v["legs"].empty());
  EXPECT_EQ(v["legs"][0]["from"], "location");
  EXPECT_EQ(v["legs"].back()["to"], "home");
  EXPECT_NEAR(v["start"]["lat"].get<double>(), request["location"]["lat"].get<double>(), 1e-12);
  EXPECT_EQ(v["completed"], request["completed"]);
  EXPECT_EQ(v["task_energies_j"][first], 1234.5);
  EXPECT_EQ(v["ordered_tasks"].size(), v["tasks"].size());
  for (const char* key : {"battery", "thresholds", "home"}) EXPECT_TRUE(v.contains(key)) << key;

  // Budget (belief checks): the vehicle's budget - E(k).
  const double basis = before["vehicle"]["budget_j"];
  EXPECT_EQ(before["vehicle"]["replan_basis_j"].get<double>(), basis);
  const double used = request["energy_consumed_j"];
  const nlohmann::json& replan = j["replan"];
  EXPECT_EQ(replan["request_id"], "r-1");
  EXPECT_NEAR(replan["budget_j"].get<double>(), basis - used, 1e-6);
  EXPECT_NEAR(v["budget_j"].get<double>(), basis - used, 1e-6);
  EXPECT_LE(v["energy_mean_j"].get<double>(), basis - used + 1e-6);
  EXPECT_NE(replan["status"], "infeasible");
  EXPECT_FALSE(replan["return_home"].get<bool>());
  EXPECT_GE(replan["solve_s"].get<double>(), 0.0);
  EXPECT_GE(replan["total_s"].get<double>(), replan["solve_s"].get<double>());

  // The stored plan is the new version, with the other vehicle's part untouched.
  EXPECT_EQ(mission_version(server, id), 2);
  const nlohmann::json again = vehicle_plan(server, id, "asv-1");
  EXPECT_EQ(again["plan_version"], 2);
  EXPECT_EQ(again["vehicle"], v);
  EXPECT_EQ(vehicle_plan(server, id, "asv-2")["vehicle"], other_before);
  auto full = server.client().Get("/v1/missions/" + id + "/plan");
  const nlohmann::json plan = body_json(full);
  EXPECT_EQ(plan["plan_version"], 2);
  std::set<std::string> held;
  for (const auto& part : plan["vehicles"]) {
    for (const auto& t : part["tasks"]) EXPECT_TRUE(held.insert(t).second) << t;
  }
  EXPECT_FALSE(held.count(first));
  for (const auto& t : plan["unassigned"]) EXPECT_FALSE(held.count(t)) << t;
}

TEST(ServerReplan, RetryGetsTheSameAnswerAndReusedIdsConflict) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json request = after_first_task(vehicle_plan(server, id, "asv-1"), "same");
  auto first = post_replan(server, id, "asv-1", request.dump());
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  // Retried as the vehicle would after a lost answer, even reformatted.
  auto retry = post_replan(server, id, "asv-1", request.dump(2), kVehicleToken);
  ASSERT_TRUE(retry);
  ASSERT_EQ(retry->status, 200) << retry->body;
  EXPECT_EQ(retry->body, first->body);
  EXPECT_EQ(mission_version(server, id), 2);  // one replan, not two

  nlohmann::json changed = request;
  changed["energy_consumed_j"] = request["energy_consumed_j"].get<double>() + 10.0;
  auto reused = post_replan(server, id, "asv-1", changed.dump());
  ASSERT_TRUE(reused);
  EXPECT_EQ(reused->status, 409) << reused->body;
  EXPECT_EQ(body_json(reused)["error"]["code"], "conflict");
  EXPECT_EQ(body_json(reused)["error"]["field"], "/request_id");
  EXPECT_EQ(mission_version(server, id), 2);

  // The same request id for another vehicle is another request.
  const nlohmann::json theirs = after_first_task(vehicle_plan(server, id, "asv-2"), "same");
  auto other = post_replan(server, id, "asv-2", theirs.dump());
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 200) << other->body;
  EXPECT_EQ(body_json(other)["plan_version"], 3);
}

TEST(ServerReplan, StaleVersionConflictsAndNamesTheCurrentOne) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json plan = vehicle_plan(server, id, "asv-1");
  ASSERT_EQ(post_replan(server, id, "asv-1", after_first_task(plan, "a").dump())->status, 200);
  // Built on version 1, whose route for asv-1 has been replaced by version 2.
  nlohmann::json stale = after_first_task(plan, "b");
  auto r = post_replan(server, id, "asv-1", stale.dump());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << r->body;
  const nlohmann::json e = body_json(r)["error"];
  EXPECT_EQ(e["code"], "conflict");
  EXPECT_EQ(e["field"], "/plan_version");
  EXPECT_NE(e["message"].get<std::string>().find("current plan version is 2"), std::string::npos)
      << e.dump();
  // A version that does not exist yet.
  stale["plan_version"] = 7;
  EXPECT_EQ(post_replan(server, id, "asv-1", stale.dump())->status, 409);
  // On the current version it goes through.
  stale["plan_version"] = 2;
  auto ok = post_replan(server, id, "asv-1", stale.dump());
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
  EXPECT_EQ(body_json(ok)["plan_version"], 3);
}

TEST(ServerReplan, VehicleTokenReplansItsOwnVehicleOnly) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json own = after_first_task(vehicle_plan(server, id, "asv-1"), "v-1");
  auto ok = post_replan(server, id, "asv-1", own.dump(), kVehicleToken);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
  const nlohmann::json theirs = after_first_task(vehicle_plan(server, id, "asv-2"), "v-2");
  auto forbidden = post_replan(server, id, "asv-2", theirs.dump(), kVehicleToken);
  ASSERT_TRUE(forbidden);
  EXPECT_EQ(forbidden->status, 403);
  // Checked first: the vehicle learns nothing about other missions either.
  EXPECT_EQ(post_replan(server, "no-such-mission", "asv-2", "{}", kVehicleToken)->status, 403);
  EXPECT_EQ(post_replan(server, id, "asv-1", own.dump(), "")->status, 401);
  EXPECT_EQ(mission_version(server, id), 2);
}

TEST(ServerReplan, TwoVehiclesReplanningAtOnceDoNotConflict) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json a = after_first_task(vehicle_plan(server, id, "asv-1"), "a");
  const nlohmann::json b = after_first_task(vehicle_plan(server, id, "asv-2"), "b");
  ASSERT_EQ(a["plan_version"], 1);
  ASSERT_EQ(b["plan_version"], 1);
  int status_a = 0, status_b = 0;
  nlohmann::json answer_a, answer_b;
  std::thread ta([&] {
    auto r = post_replan(server, id, "asv-1", a.dump());
    status_a = r ? r->status : -1;
    if (r && r->status == 200) answer_a = body_json(r);
  });
  std::thread tb([&] {
    auto r = post_replan(server, id, "asv-2", b.dump());
    status_b = r ? r->status : -1;
    if (r && r->status == 200) answer_b = body_json(r);
  });
  ta.join();
  tb.join();
  ASSERT_EQ(status_a, 200);
  ASSERT_EQ(status_b, 200);
  const std::set<int> versions{answer_a["plan_version"].get<int>(),
                               answer_b["plan_version"].get<int>()};
  EXPECT_EQ(versions, (std::set<int>{2, 3}));
  // The latest version has both new routes: neither replan lost the other's.
  auto full = server.client().Get("/v1/missions/" + id + "/plan");
  const nlohmann::json plan = body_json(full);
  EXPECT_EQ(plan["plan_version"], 3);
  for (const auto& part : plan["vehicles"]) {
    const nlohmann::json& mine = part["id"] == "asv-1" ? answer_a : answer_b;
    EXPECT_EQ(part["tasks"], mine["vehicle"]["tasks"]) << part["id"];
    EXPECT_EQ(part["route_version"], mine["plan_version"]);
  }
}

TEST(ServerReplan, RestartRebuildsTheStateAndKeepsEarlierAnswers) {
  TempDb db;
  std::string id, first_body;
  nlohmann::json request;
  {
    TestServer server(db.path());
    id = post_and_wait(server, two_vehicle_mission());
    request = after_first_task(vehicle_plan(server, id, "asv-1"), "before-restart");
    auto r = post_replan(server, id, "asv-1", request.dump());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    first_body = r->body;
  }
  TestServer server(db.path());
  auto retry = post_replan(server, id, "asv-1", request.dump());
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->status, 200);
  EXPECT_EQ(retry->body, first_body);
  // A new replan needs the planning state, rebuilt from the stored mission.
  const nlohmann::json plan = vehicle_plan(server, id, "asv-1");
  ASSERT_EQ(plan["plan_version"], 2);
  nlohmann::json next = request;
  next["request_id"] = "after-restart";
  next["plan_version"] = 2;
  next["energy_consumed_j"] = request["energy_consumed_j"].get<double>() + 500.0;
  if (plan["vehicle"]["ordered_tasks"].size() >= 1) {
    next["completed"].push_back(plan["vehicle"]["tasks"][0]);
    next["location"] = {{"x", plan["vehicle"]["ordered_tasks"][0]["x_m"]},
                        {"y", plan["vehicle"]["ordered_tasks"][0]["y_m"]}};
  }
  auto r = post_replan(server, id, "asv-1", next.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json j = body_json(r);
  EXPECT_EQ(j["plan_version"], 3);
  for (const auto& t : j["vehicle"]["tasks"]) {
    EXPECT_EQ(std::count(next["completed"].begin(), next["completed"].end(), t), 0) << t;
  }
  // Energy is cumulative from the mission start: the basis stays the first route's mu_Hp.
  EXPECT_NEAR(
      j["replan"]["budget_j"].get<double>(),
      plan["vehicle"]["replan_basis_j"].get<double>() - next["energy_consumed_j"].get<double>(),
      1e-6);
}

TEST(ServerReplan, NoEnergyLeftStillAnswersWithTheWayHome) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  nlohmann::json request = after_first_task(vehicle_plan(server, id, "asv-1"), "empty");
  request["energy_consumed_j"] = 1e9;
  auto r = post_replan(server, id, "asv-1", request.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json j = body_json(r);
  EXPECT_EQ(j["replan"]["status"], "infeasible");
  EXPECT_TRUE(j["replan"]["return_home"].get<bool>());
  EXPECT_EQ(j["replan"]["budget_j"], 0.0);
  EXPECT_TRUE(j["vehicle"]["tasks"].empty());
  ASSERT_EQ(j["vehicle"]["legs"].size(), 1u);
  EXPECT_EQ(j["vehicle"]["legs"][0]["to"], "home");
}

TEST(ServerReplan, UnknownMissionOrVehicleAndMissionsNotReady) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const std::string body = after_first_task(vehicle_plan(server, id, "asv-1"), "x").dump();
  EXPECT_EQ(post_replan(server, "no-such-mission", "asv-1", body)->status, 404);
  auto unknown = post_replan(server, id, "asv-9", body);
  EXPECT_EQ(unknown->status, 404) << unknown->body;

  // A slower mission keeps the single planning worker busy, so the one behind it is queued.
  nlohmann::json slow = two_vehicle_mission();
  slow["planner"]["samples"] = 4000;
  auto cli = server.client();
  auto busy = cli.Post("/v1/missions", slow.dump(), "application/json");
  auto queued = cli.Post("/v1/missions", two_vehicle_mission().dump(), "application/json");
  ASSERT_EQ(queued->status, 201);
  const std::string pending = body_json(queued)["id"];
  auto r = post_replan(server, pending, "asv-1", body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << r->body;
  EXPECT_EQ(body_json(r)["error"]["code"], "conflict");
  cli.Get("/v1/missions/" + pending + "?wait=30");
}

TEST(ServerReplan, BadInputGetsA400NamingTheField) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server, two_vehicle_mission());
  const nlohmann::json plan = vehicle_plan(server, id, "asv-1");
  const nlohmann::json good = after_first_task(plan, "good");
  const std::string t0 = plan["vehicle"]["tasks"][0], t1 = plan["vehicle"]["tasks"][1];
  struct Case {
    std::string name;
    std::string body;
    std::string field;  // expected JSON pointer; "" when the error has none
  };
  const auto with = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json j = good;
    j[key] = value;
    return j.dump();
  };
  const auto without = [&](const std::string& key) {
    nlohmann::json j = good;
    j.erase(key);
    return j.dump();
  };
  const std::vector<Case> cases = {
      {"missing request_id", without("request_id"), "/request_id"},
      {"empty request_id", with("request_id", ""), "/request_id"},
      {"long request_id", with("request_id", std::string(129, 'r')), "/request_id"},
      {"numeric request_id", with("request_id", 5), "/request_id"},
      {"plan_version string", with("plan_version", "1"), "/plan_version"},
      {"plan_version fraction", with("plan_version", 1.5), "/plan_version"},
      {"plan_version zero", with("plan_version", 0), "/plan_version"},
      {"missing completed", without("completed"), "/completed"},
      {"completed not a list", with("completed", "m1"), "/completed"},
      {"completed number", with("completed", {1}), "/completed/0"},
      {"unknown completed task", with("completed", {t0, t1, "nope"}), "/completed/2"},
      {"unknown skipped task", with("skipped", {"nope"}), "/skipped/0"},
      {"completed and skipped", with("skipped", {t0}), "/skipped/0"},
      {"unknown task energy", with("task_energies", {{"nope", 1.0}}), "/task_energies/nope"},
      {"negative task energy", with("task_energies", {{t0, -1.0}}), "/task_energies/" + t0},
      {"negative energy", with("energy_consumed_j", -1.0), "/energy_consumed_j"},
      {"energy string", with("energy_consumed_j", "10"), "/energy_consumed_j"},
      {"missing energy", without("energy_consumed_j"), "/energy_consumed_j"},
      {"missing location", without("location"), "/location"},
      {"latitude out of range", with("location", {{"lat", 91.0}, {"lon", 147.0}}), "/location/lat"},
      {"x without y", with("location", {{"x", 1.0}}), "/location/y"},
      {"lat and x", with("location", {{"lat", -41.43}, {"lon", 147.18}, {"x", 1.0}}),
       "/location/x"},
      {"location far away", with("location", {{"lat", 0.0}, {"lon", 0.0}}), "/location"},
      {"unknown field", with("energy_used_j", 1.0), "/energy_used_j"},
      {"not an object", "[1, 2]", ""},
      {"NaN is not JSON",
       R"({"request_id": "n", "plan_version": 1, "completed": [], "skipped": [],
           "location": {"x": 0, "y": 0}, "energy_consumed_j": NaN})",
       ""},
      {"malformed", "{\"request_id\": ", ""},
  };
  for (const Case& c : cases) {
    auto r = post_replan(server, id, "asv-1", c.body);
    ASSERT_TRUE(r) << c.name;
    EXPECT_EQ(r->status, 400) << c.name << ": " << r->body;
    const nlohmann::json e = nlohmann::json::parse(r->body, nullptr, false);
    ASSERT_TRUE(e.contains("error")) << c.name << ": " << r->body;
    if (!c.field.empty()) {
      EXPECT_EQ(e["error"]["field"], c.field) << c.name << ": " << r->body;
    }
  }
  EXPECT_EQ(mission_version(server, id), 1);  // nothing replanned
  auto ok = post_replan(server, id, "asv-1", good.dump());
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
}

}  // namespace
}  // namespace waverley::server::testing
