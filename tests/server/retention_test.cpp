// Issue 11's storage bounds on a real server and database: per-vehicle rate limits on replans
// and telemetry (429 rate_limited with Retry-After, other vehicles unaffected), the retention of
// plan versions, replan answers and telemetry samples, the SQLite file in incremental
// auto-vacuum, and the options' validation naming each flag.
#include "test_server.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/rate_limit.hpp"
#include "waverley/server/store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <functional>

namespace waverley::server::testing {
namespace {

using Clock = RateLimiter::Clock;

TEST(ServerRateLimiter, BucketEmptiesThenRefillsAtTheRate) {
  RateLimiter limiter({2.0, 3.0});  // 2 per second, 3 at once
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(limiter.take("a", t0)) << i;
  const auto refused = limiter.take("a", t0);
  ASSERT_TRUE(refused);
  EXPECT_EQ(*refused, 1);               // half a second to the next token, rounded up
  EXPECT_FALSE(limiter.take("b", t0));  // another vehicle has its own bucket
  EXPECT_FALSE(limiter.take("a", t0 + std::chrono::milliseconds(500)));
  EXPECT_TRUE(limiter.take("a", t0 + std::chrono::milliseconds(500)));
  // Idle buckets refill to the burst, not beyond.
  const Clock::time_point later = t0 + std::chrono::seconds(100);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(limiter.take("a", later)) << i;
  EXPECT_TRUE(limiter.take("a", later));
}

TEST(ServerRateLimiter, SlowRatesAskForLongerRetries) {
  RateLimiter limiter({0.1, 1.0});  // one per 10 s
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(limiter.take("a", t0));
  EXPECT_EQ(limiter.take("a", t0).value_or(0), 10);
  RateLimiter unlimited({0.0, 1.0});
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(unlimited.take("a", t0));
}

// An in-process server with `config` changed by `edit`, for the options TestServer does not take.
class ConfiguredServer {
 public:
  ConfiguredServer(const std::string& db, const std::function<void(ServerConfig&)>& edit) {
    ServerConfig c = quiet_config(db);
    edit(c);
    server_ = std::make_unique<Server>(std::move(c));
    server_->start();
  }
  ~ConfiguredServer() { server_->stop(); }
  httplib::Client client() const {
    httplib::Client cli("127.0.0.1", server_->port());
    validate_answers(cli, server_->port());
    cli.set_read_timeout(30, 0);
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    return cli;
  }
  std::string ready_mission(const nlohmann::json& mission = medium_mission()) const {
    httplib::Client cli = client();
    const std::string id = create_mission(cli, mission);
    auto r = cli.Get("/v1/missions/" + id + "?wait=30");
    EXPECT_EQ(body_json(r)["status"], "ready") << r->body;
    return id;
  }

 private:
  std::unique_ptr<Server> server_;
};

nlohmann::json telemetry_batch(int from, int count) {
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i < count; ++i) samples.push_back({{"t", from + i}, {"speed_mps", 1.0}});
  return {{"samples", samples}};
}

// A replan from the vehicle's first task, on the current version.
nlohmann::json replan_request(httplib::Client& cli, const std::string& id, const std::string& rid) {
  auto plan = cli.Get("/v1/missions/" + id + "/vehicles/asv-1/plan");
  const nlohmann::json p = body_json(plan);
  const nlohmann::json& task = p["vehicle"]["ordered_tasks"].at(0);
  return {{"request_id", rid},
          {"plan_version", p["plan_version"]},
          {"completed", nlohmann::json::array()},
          {"skipped", nlohmann::json::array()},
          {"location", {{"lat", task["lat"]}, {"lon", task["lon"]}}},
          {"energy_consumed_j", 0.0}};
}

void expect_rate_limited(const httplib::Result& r) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 429) << r->body;
  EXPECT_EQ(body_json(r)["error"]["code"], "rate_limited");
  const std::string retry = r->get_header_value("Retry-After");
  ASSERT_FALSE(retry.empty());
  EXPECT_GE(std::stoi(retry), 1);
}

TEST(ServerRateLimit, TelemetryOverTheBurstGets429PerVehicle) {
  TempDb db;
  ConfiguredServer server(db.path(), [](ServerConfig& c) { c.rate_limits.telemetry = {0.01, 2}; });
  const std::string id = server.ready_mission(two_vehicle_mission());
  httplib::Client cli = server.client();
  const std::string asv1 = "/v1/missions/" + id + "/vehicles/asv-1/telemetry";
  for (int i = 0; i < 2; ++i) {
    auto ok = post(cli, asv1, telemetry_batch(10 * i, 1));
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 200) << ok->body;
  }
  auto refused = post(cli, asv1, telemetry_batch(100, 1));
  expect_rate_limited(refused);
  EXPECT_EQ(std::stoi(refused->get_header_value("Retry-After")), 100);  // 1 / 0.01 per s
  // Nothing of the refused batch was stored; the other vehicle still posts; reads are not
  // limited.
  auto stored = cli.Get(asv1);
  ASSERT_TRUE(stored);
  EXPECT_EQ(body_json(stored)["samples"].size(), 2u);
  auto other = post(cli, "/v1/missions/" + id + "/vehicles/asv-2/telemetry", telemetry_batch(0, 1));
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 200) << other->body;
}

TEST(ServerRateLimit, ReplansOverTheBurstGet429) {
  TempDb db;
  ConfiguredServer server(db.path(), [](ServerConfig& c) { c.rate_limits.replan = {0.01, 1}; });
  const std::string id = server.ready_mission();
  httplib::Client cli = server.client();
  const std::string path = "/v1/missions/" + id + "/vehicles/asv-1/replan";
  auto first = post(cli, path, replan_request(cli, id, "r-1"));
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 200) << first->body;
  expect_rate_limited(post(cli, path, replan_request(cli, id, "r-2")));
  // The refused request stored nothing: the mission is still at the first replan's version.
  auto status = cli.Get("/v1/missions/" + id);
  EXPECT_EQ(body_json(status)["plan_version"], 2);
}

TEST(ServerRetention, KeepsTheInitialPlanAndTheLatestVersionsAndReplans) {
  TempDb db;
  const std::size_t kept = 2;
  std::string id;
  std::vector<std::pair<std::string, std::string>> sent;  // body, answer
  {
    ConfiguredServer server(db.path(), [&](ServerConfig& c) {
      c.retention.plan_versions = kept;
      c.retention.replans = kept;
    });
    id = server.ready_mission();
    httplib::Client cli = server.client();
    const std::string path = "/v1/missions/" + id + "/vehicles/asv-1/replan";
    for (int i = 1; i <= 6; ++i) {
      const std::string body = replan_request(cli, id, "r-" + std::to_string(i)).dump();
      auto r = cli.Post(path, body, "application/json");
      ASSERT_TRUE(r);
      ASSERT_EQ(r->status, 200) << r->body;
      sent.emplace_back(body, r->body);
    }
    // The latest two request_ids replay byte for byte; the oldest is no longer held, so the
    // same request is planned again (a new version), not a replay.
    for (std::size_t i = sent.size() - kept; i < sent.size(); ++i) {
      auto again = cli.Post(path, sent[i].first, "application/json");
      ASSERT_TRUE(again);
      EXPECT_EQ(again->get_header_value("Idempotent-Replay"), "true");
      EXPECT_EQ(again->body, sent[i].second);
    }
    auto old = cli.Post(path, replan_request(cli, id, "r-1").dump(), "application/json");
    ASSERT_TRUE(old);
    EXPECT_EQ(old->status, 200) << old->body;
    EXPECT_EQ(old->get_header_value("Idempotent-Replay"), "");
    EXPECT_EQ(body_json(old)["plan_version"], 8);
    // A pruned version is 404 like one that never existed; the latest and the first are there.
    auto pruned = cli.Get("/v1/missions/" + id + "/plan.geojson?version=3");
    ASSERT_TRUE(pruned);
    EXPECT_EQ(pruned->status, 404) << pruned->body;
    auto initial = cli.Get("/v1/missions/" + id + "/plan.geojson?version=1");
    ASSERT_TRUE(initial);
    EXPECT_EQ(initial->status, 200);
  }
  Store store(db.path());
  EXPECT_TRUE(store.plan(id, 1));
  for (int v = 2; v <= 6; ++v) EXPECT_FALSE(store.plan(id, v)) << v;
  EXPECT_TRUE(store.plan(id, 7));
  EXPECT_TRUE(store.plan(id, 8));
}

std::vector<double> stored_t(httplib::Client& cli, const std::string& path) {
  auto r = cli.Get(path + "?limit=10000");
  EXPECT_EQ(r->status, 200) << r->body;
  const nlohmann::json page = body_json(r);
  std::vector<double> out;
  for (const auto& s : page["samples"]) out.push_back(s["t"]);
  return out;
}

TEST(ServerRetention, KeepsTheLatestTelemetrySamplesPerVehicle) {
  TempDb db;
  ConfiguredServer server(db.path(), [](ServerConfig& c) { c.retention.telemetry_samples = 5; });
  const std::string id = server.ready_mission(two_vehicle_mission());
  httplib::Client cli = server.client();
  const std::string asv1 = "/v1/missions/" + id + "/vehicles/asv-1/telemetry";
  const std::string asv2 = "/v1/missions/" + id + "/vehicles/asv-2/telemetry";
  ASSERT_EQ(post(cli, asv1, telemetry_batch(1, 20))->status, 200);
  ASSERT_EQ(post(cli, asv2, telemetry_batch(1, 3))->status, 200);
  EXPECT_EQ(stored_t(cli, asv1), (std::vector<double>{16, 17, 18, 19, 20}));
  EXPECT_EQ(stored_t(cli, asv2), (std::vector<double>{1, 2, 3}));  // per vehicle
  // The answer counts what the batch added; pruning comes after, in the same transaction.
  auto r = post(cli, asv1, telemetry_batch(21, 10));
  ASSERT_TRUE(r);
  EXPECT_EQ(body_json(r)["accepted"], 10);
  EXPECT_EQ(stored_t(cli, asv1), (std::vector<double>{26, 27, 28, 29, 30}));
}

std::int64_t pragma(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &s, nullptr), SQLITE_OK);
  const std::int64_t v = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

TEST(ServerRetention, DatabaseIsInIncrementalAutoVacuum) {
  TempDb db;
  { Store store(db.path()); }
  EXPECT_EQ(pragma(db.path(), "PRAGMA auto_vacuum"), 2);  // INCREMENTAL
  // A file made before (auto_vacuum NONE) is converted on open.
  TempDb old;
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(old.path().c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  ASSERT_EQ(pragma(old.path(), "PRAGMA auto_vacuum"), 0);
  { Store store(old.path()); }
  EXPECT_EQ(pragma(old.path(), "PRAGMA auto_vacuum"), 2);
}

TEST(ServerRetention, OptionsAreValidatedNamingTheFlag) {
  const std::vector<std::pair<std::function<void(ServerConfig&)>, std::string>> cases = {
      {[](ServerConfig& c) { c.rate_limits.replan.per_second = -1; }, "--replan-rate"},
      {[](ServerConfig& c) { c.rate_limits.replan.burst = 0.5; }, "--replan-burst"},
      {[](ServerConfig& c) { c.rate_limits.telemetry.per_second = std::nan(""); },
       "--telemetry-rate"},
      {[](ServerConfig& c) { c.rate_limits.telemetry.burst = 0; }, "--telemetry-burst"},
  };
  for (const auto& [edit, field] : cases) {
    ServerConfig c;
    edit(c);
    try {
      c.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field);
    }
  }
  ServerConfig keep_all;
  keep_all.retention = {0, 0, 0};
  keep_all.rate_limits.replan.per_second = 0;
  EXPECT_NO_THROW(keep_all.validate());
}

}  // namespace
}  // namespace waverley::server::testing
