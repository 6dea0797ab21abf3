// Two server replicas sharing one PostgreSQL database (each a real Server on its own port in
// this process): any replica serves any request. Missions planned by whichever claims them,
// replans idempotent and 409 on stale versions whichever replica gets them, telemetry and
// commands exactly once, events seen on every replica with Last-Event-ID working on any, and
// a job whose replica died taken over when its lease runs out.
#include "../server/test_server.hpp"
#include "../support/postgres_cluster.hpp"
#include "database.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <thread>

namespace waverley::server::testing {
namespace {

// A replica on `uri` named `name`, with a short job lease so that takeovers are quick.
std::unique_ptr<TestServer> replica(const std::string& uri, const std::string& name) {
  return std::make_unique<TestServer>(uri, [&](ServerConfig& c) {
    c.replica_id = name;
    c.job_lease_s = 3;
  });
}

nlohmann::json get_json(const TestServer& server, const std::string& path) {
  auto r = server.client().Get(path);
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 200) << path << ": " << r->body;
  return body_json(r);
}

std::string wait_ready(const TestServer& server, const std::string& id) {
  return get_json(server, "/v1/missions/" + id + "?wait=30")["status"];
}

// A replan report from the vehicle's plan as `server` has it: the first task done.
nlohmann::json first_task_done(const TestServer& server, const std::string& id,
                               const std::string& vehicle, const std::string& request_id) {
  const nlohmann::json plan =
      get_json(server, "/v1/missions/" + id + "/vehicles/" + vehicle + "/plan");
  const nlohmann::json& v = plan["vehicle"];
  const nlohmann::json& a = v["ordered_tasks"].at(0);
  return {{"request_id", request_id},
          {"plan_version", plan["plan_version"]},
          {"completed", {a["id"]}},
          {"skipped", nlohmann::json::array()},
          {"location", {{"lat", a["lat"]}, {"lon", a["lon"]}}},
          {"energy_consumed_j", v["legs"][0]["mean_j"]}};
}

httplib::Result replan(const TestServer& server, const std::string& id, const std::string& vehicle,
                       const nlohmann::json& body) {
  return server.client().Post("/v1/missions/" + id + "/vehicles/" + vehicle + "/replan",
                              body.dump(), "application/json");
}

// The ids and types of a mission's events as one replica serves them (?once).
std::vector<std::pair<std::uint64_t, std::string>> events(const TestServer& server,
                                                          const std::string& id,
                                                          std::uint64_t after = 0) {
  httplib::Headers headers;
  if (after) headers.emplace("Last-Event-ID", std::to_string(after));
  auto r = server.client().Get("/v1/missions/" + id + "/events?once=1", headers);
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  std::vector<std::pair<std::uint64_t, std::string>> out;
  static const std::regex record(R"(id: (\d+)\nevent: (\w+)\n)");
  for (std::sregex_iterator it(r->body.begin(), r->body.end(), record), end; it != end; ++it) {
    out.emplace_back(std::stoull((*it)[1]), (*it)[2]);
  }
  return out;
}

// Replicas a and b, and a two-vehicle mission posted to a.
struct TwoReplicas {
  explicit TwoReplicas(const std::string& uri)
      : a(replica(uri, "a")),
        b(replica(uri, "b")),
        mission(create_mission(*a, two_vehicle_mission())) {}
  std::unique_ptr<TestServer> a, b;
  std::string mission;
};

TEST(Replicas, AMissionCreatedOnOneIsPlannedOnceAndVisibleOnBoth) {
  WAVERLEY_FRESH_POSTGRES(uri);
  auto a = replica(uri, "a");
  auto b = replica(uri, "b");
  const std::string id = create_mission(*a);
  EXPECT_EQ(wait_ready(*b, id), "ready");
  EXPECT_EQ(get_json(*a, "/v1/missions/" + id)["plan_version"], 1);
  // Both list it; one plan version was made, whoever planned it.
  for (const auto* s : {a.get(), b.get()}) {
    const auto list = get_json(*s, "/v1/missions")["missions"];
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0]["id"], id);
  }
  EXPECT_EQ(get_json(*b, "/v1/missions/" + id + "/plan")["plan_version"], 1);
  const auto seen = events(*b, id);
  EXPECT_EQ(
      std::count_if(seen.begin(), seen.end(), [](const auto& e) { return e.second == "plan"; }), 1);
}

TEST(Replicas, ReplansAreIdempotentAndStaleVersionsConflictOnEitherReplica) {
  WAVERLEY_FRESH_POSTGRES(uri);
  const TwoReplicas replicas(uri);
  const TestServer* a = replicas.a.get();
  const TestServer* b = replicas.b.get();
  const std::string& id = replicas.mission;
  ASSERT_EQ(wait_ready(*a, id), "ready");
  const nlohmann::json report = first_task_done(*a, id, "asv-1", "r-1");
  auto first = replan(*a, id, "asv-1", report);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  // The vehicle retries through the other replica (its first answer lost): the same answer.
  auto retry = replan(*b, id, "asv-1", report);
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->status, 200) << retry->body;
  EXPECT_EQ(retry->get_header_value("Idempotent-Replay"), "true");
  EXPECT_EQ(retry->body, first->body);
  EXPECT_EQ(get_json(*b, "/v1/missions/" + id)["plan_version"], 2);
  // A new request on the version asv-1's route changed from: 409 on both.
  nlohmann::json stale = report;
  stale["request_id"] = "r-2";
  for (const auto* s : {a, b}) {
    auto r = replan(*s, id, "asv-1", stale);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409) << r->body;
    EXPECT_EQ(body_json(r)["error"]["field"], "/plan_version");
  }
}

TEST(Replicas, ReplansOfOneMissionOnBothReplicasAtOnceEachGetTheirOwnVersion) {
  WAVERLEY_FRESH_POSTGRES(uri);
  const TwoReplicas replicas(uri);
  const TestServer* a = replicas.a.get();
  const TestServer* b = replicas.b.get();
  const std::string& id = replicas.mission;
  ASSERT_EQ(wait_ready(*a, id), "ready");
  const nlohmann::json one = first_task_done(*a, id, "asv-1", "one");
  const nlohmann::json two = first_task_done(*b, id, "asv-2", "two");
  // Each answer's status and body (a Result holds a connection's state: not shared).
  std::pair<int, std::string> r1, r2;
  const auto send = [&](const TestServer& s, const std::string& vehicle,
                        const nlohmann::json& body) {
    auto r = replan(s, id, vehicle, body);
    return r ? std::make_pair(r->status, r->body) : std::make_pair(0, std::string());
  };
  std::thread t([&] { r1 = send(*a, "asv-1", one); });
  r2 = send(*b, "asv-2", two);
  t.join();
  ASSERT_EQ(r1.first, 200) << r1.second;
  ASSERT_EQ(r2.first, 200) << r2.second;
  const std::set<int> versions = {nlohmann::json::parse(r1.second)["plan_version"].get<int>(),
                                  nlohmann::json::parse(r2.second)["plan_version"].get<int>()};
  EXPECT_EQ(versions, (std::set<int>{2, 3}));
  // The later version holds both replans: neither overwrote the other's route.
  const nlohmann::json plan = get_json(*b, "/v1/missions/" + id + "/plan");
  EXPECT_EQ(plan["plan_version"], 3);
  for (const auto& v : plan["vehicles"]) {
    EXPECT_EQ(v["completed"].size(), 1u) << v.dump();
  }
}

TEST(Replicas, TelemetryAndCommandsAreStoredExactlyOnceAcrossReplicas) {
  WAVERLEY_FRESH_POSTGRES(uri);
  auto a = replica(uri, "a");
  auto b = replica(uri, "b");
  const std::string id = create_mission(*a);
  ASSERT_EQ(wait_ready(*a, id), "ready");
  const std::string path = "/v1/missions/" + id + "/vehicles/asv-1/telemetry";
  const auto sample = [](double t) {
    return nlohmann::json{{"t", t},           {"lat", -41.431043}, {"lon", 147.188485},
                          {"x", 0.0},         {"y", 0.7 * t},      {"heading_deg", 0.0},
                          {"speed_mps", 0.7}, {"power_w", 115.0},  {"energy_j", 115.0 * t},
                          {"mode", "transit"}};
  };
  const nlohmann::json batch = {{"samples", {sample(1.0), sample(2.0)}}};
  auto first = a->client().Post(path, batch.dump(), "application/json");
  auto again = b->client().Post(path, batch.dump(), "application/json");
  ASSERT_TRUE(first && again);
  ASSERT_EQ(first->status, 200) << first->body;
  ASSERT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(body_json(first)["accepted"], 2);
  EXPECT_EQ(body_json(again)["accepted"], 0);
  EXPECT_EQ(body_json(again)["duplicates"], 2);
  EXPECT_EQ(get_json(*b, path)["samples"].size(), 2u);

  // Operators on both replicas at once: one gapless sequence for the vehicle.
  const std::string commands = "/v1/missions/" + id + "/vehicles/asv-1/commands";
  const auto send = [&](const TestServer& s, int n) {
    for (int i = 0; i < n; ++i) {
      auto r = s.client().Post(commands, R"({"command": "pause"})", "application/json");
      EXPECT_TRUE(r);
      if (r) {
        EXPECT_EQ(r->status, 201) << r->body;
      }
    }
  };
  std::thread t([&] { send(*a, 10); });
  send(*b, 10);
  t.join();
  const nlohmann::json listed = get_json(*a, commands + "?after=0");
  ASSERT_EQ(listed["commands"].size(), 20u) << listed.dump();
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(listed["commands"][i]["seq"], i + 1);
}

TEST(Replicas, EventsCausedOnOneReplicaReachSubscribersOfTheOtherAndResumeAnywhere) {
  WAVERLEY_FRESH_POSTGRES(uri);
  const TwoReplicas replicas(uri);
  const TestServer* a = replicas.a.get();
  const TestServer* b = replicas.b.get();
  const std::string& id = replicas.mission;
  ASSERT_EQ(wait_ready(*a, id), "ready");
  // A live stream on b, open before a replan on a.
  httplib::Client live = b->client();
  std::string received;
  std::atomic<bool> got_replan{false};
  std::thread subscriber([&] {
    live.Get("/v1/missions/" + id + "/events", [&](const char* data, std::size_t n) {
      received.append(data, n);
      if (received.find("event: replan") != std::string::npos) got_replan = true;
      return !got_replan;
    });
  });
  const auto before = events(*b, id);
  ASSERT_FALSE(before.empty());
  auto r = replan(*a, id, "asv-1", first_task_done(*a, id, "asv-1", "ev-1"));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  for (int i = 0; i < 100 && !got_replan; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  live.stop();
  subscriber.join();
  EXPECT_TRUE(got_replan) << received;
  // Both replicas serve the same log: the same ids, in the same order.
  const auto on_a = events(*a, id);
  const auto on_b = events(*b, id);
  EXPECT_EQ(on_a, on_b);
  ASSERT_GT(on_b.size(), before.size());
  EXPECT_EQ(on_b.back().second, "replan");
  // Resuming on a from the last id b had sent before the replan: exactly what came after.
  const auto resumed = events(*a, id, before.back().first);
  const std::vector<std::pair<std::uint64_t, std::string>> expected(
      on_b.begin() + static_cast<std::ptrdiff_t>(before.size()), on_b.end());
  EXPECT_EQ(resumed, expected);
}

TEST(Replicas, AJobClaimedByADeadReplicaIsPlannedElsewhereWhenItsLeaseRunsOut) {
  WAVERLEY_FRESH_POSTGRES(uri);
  std::string id;
  {
    // A replica that accepted a mission and claimed it, then died before planning it: its
    // claim is in the store, its lease (3 s) never renewed.
    Store dead(uri);
    dead.insert_mission({"m-dead", medium_mission().dump(), "queued", "", unix_seconds_now()});
    ASSERT_EQ(dead.claim_job(JobKind::kMission, "ghost", 3), "m-dead");
  }
  auto a = replica(uri, "a");
  EXPECT_EQ(get_json(*a, "/v1/missions/m-dead")["status"], "planning");
  EXPECT_EQ(wait_ready(*a, "m-dead"), "ready");
  EXPECT_EQ(get_json(*a, "/v1/missions/m-dead")["plan_version"], 1);
}

}  // namespace
}  // namespace waverley::server::testing
