// A server killed with SIGKILL loses nothing it acknowledged and fails no acknowledged mission:
// the server runs in a forked child (so the kill is real), and a fresh server on the same
// database file serves what it answered. CyclesUnderLoad restarts it again and again on the same
// file (each cycle: start, wait until what the start re-queued is planned, one replan, then
// 0.2-0.8 s of clients posting missions into a queue of 1 kept full, telemetry and replans, then
// SIGKILL); WAVERLEY_SIGKILL_CYCLES sets the number of cycles, 10 by default (3 under
// AddressSanitizer; bench/loadtest/sigkill_cycles.sh runs 100 and prints the counts).
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <thread>
#include <vector>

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

// --- Cycles under load ---------------------------------------------------------------------

// The server every cycle runs: a queue of 1 that the posting clients keep full, so that a kill
// leaves more unfinished missions (running, queued, and rows of cut-off requests) than the queue
// holds; no rate limits and no retention, so every acknowledged replan stays replayable.
ServerConfig cycle_config(const std::string& db) {
  ServerConfig c = quiet_config(db);
  c.queue_capacity = 1;
  c.http_threads = 8;
  c.rate_limits = {};
  c.rate_limits.replan.per_second = 0.0;
  c.rate_limits.telemetry.per_second = 0.0;
  c.retention.plan_versions = 0;
  c.retention.replans = 0;
  c.retention.telemetry_samples = 0;
  return c;
}

// A planning job of a few tens of milliseconds (the home and four tasks of the medium mission),
// so that missions are in every state at the kill and the queue moves within a cycle.
nlohmann::json quick_mission() {
  nlohmann::json m = medium_mission();
  m["features"].erase(m["features"].begin() + 5, m["features"].end());
  m["planner"]["samples"] = 50;
  m["planner"]["scenarios"] = 20;
  m["planner"]["route_scenarios"] = 16;
  m["planner"]["time_limit_s"] = 0.05;
  return m;
}

httplib::Client plain_client(int port) {
  httplib::Client cli("127.0.0.1", port);
  cli.set_bearer_token_auth(kOperatorToken.c_str());
  cli.set_connection_timeout(2, 0);
  cli.set_read_timeout(5, 0);
  return cli;
}

// What the clients got a success answer for, across all cycles.
struct Acknowledged {
  std::mutex mutex;
  std::vector<std::string> missions;
  std::set<double> telemetry_t;
  std::map<std::string, std::pair<std::string, std::string>> replans;  // id -> (body, answer)
  std::map<std::string, std::size_t> outcomes;  // "endpoint status" -> count, for the summary

  void count(const char* endpoint, const httplib::Result& r) {
    std::lock_guard lock(mutex);
    ++outcomes[std::string(endpoint) + ' ' + (r ? std::to_string(r->status) : "cut")];
  }
};

// One cycle's clients: one posts missions, one posts telemetry, one replans, until `stop`.
void run_load(int port, const std::string& ready_id, const nlohmann::json& first_task,
              std::atomic<bool>& stop, std::atomic<long>& counter, Acknowledged& acked) {
  const std::string base = "/v1/missions/" + ready_id + "/vehicles/asv-1/";
  std::vector<std::thread> threads;
  {
    threads.emplace_back([&, port] {
      httplib::Client cli = plain_client(port);
      const std::string body = quick_mission().dump();
      while (!stop) {
        auto r = cli.Post("/v1/missions", body, "application/json");
        acked.count("mission", r);
        if (r && r->status == 201) {
          std::lock_guard lock(acked.mutex);
          acked.missions.push_back(nlohmann::json::parse(r->body)["id"]);
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));  // queue full or killed
        }
      }
    });
  }
  threads.emplace_back([&, port] {
    httplib::Client cli = plain_client(port);
    while (!stop) {
      const double t = static_cast<double>(++counter);
      const nlohmann::json batch = {{"samples", {{{"t", t}, {"speed_mps", 1.5}}}}};
      auto r = cli.Post(base + "telemetry", batch.dump(), "application/json");
      acked.count("telemetry", r);
      if (r && r->status == 200) {
        std::lock_guard lock(acked.mutex);
        acked.telemetry_t.insert(t);
      }
    }
  });
  threads.emplace_back([&, port] {
    httplib::Client cli = plain_client(port);
    while (!stop) {
      auto plan = cli.Get(base + "plan");
      if (!plan || plan->status != 200) continue;
      const std::string request_id = "kill-" + std::to_string(++counter);
      const nlohmann::json body = {
          {"request_id", request_id},
          {"plan_version", nlohmann::json::parse(plan->body)["plan_version"]},
          {"completed", nlohmann::json::array()},
          {"skipped", nlohmann::json::array()},
          {"location", first_task},
          {"energy_consumed_j", 0.0}};
      auto r = cli.Post(base + "replan", body.dump(), "application/json");
      acked.count("replan", r);
      if (r && r->status == 200) {
        std::lock_guard lock(acked.mutex);
        acked.replans[request_id] = {body.dump(), r->body};
      }
    }
  });
  for (auto& t : threads) t.join();
}

// Waits until the server has planned what its start re-queued (no job queued or running), so
// that every cycle makes progress however slow the machine is; false after 60 s.
bool wait_until_idle(int port) {
  httplib::Client cli = plain_client(port);
  const auto gauge = [](const std::string& text, const std::string& name) {
    const std::size_t at = text.find('\n' + name + ' ');
    return at == std::string::npos ? -1L : std::stol(text.substr(at + name.size() + 2));
  };
  for (int i = 0; i < 6000; ++i) {
    auto r = cli.Get("/metrics");
    if (r && r->status == 200 && gauge(r->body, "waverley_jobs_queued") == 0 &&
        gauge(r->body, "waverley_jobs_running") == 0) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// One replan before the load (acknowledged like the others): it rebuilds the mission's planning
// state after the restart, which would otherwise take most of a short cycle.
void warm_up_replan(int port, const std::string& ready_id, const nlohmann::json& first_task,
                    std::atomic<long>& counter, Acknowledged& acked) {
  httplib::Client cli = plain_client(port);
  cli.set_read_timeout(60, 0);
  const std::string base = "/v1/missions/" + ready_id + "/vehicles/asv-1/";
  auto plan = cli.Get(base + "plan");
  ASSERT_TRUE(plan);
  const std::string request_id = "kill-" + std::to_string(++counter);
  const nlohmann::json body = {{"request_id", request_id},
                               {"plan_version", nlohmann::json::parse(plan->body)["plan_version"]},
                               {"completed", nlohmann::json::array()},
                               {"skipped", nlohmann::json::array()},
                               {"location", first_task},
                               {"energy_consumed_j", 0.0}};
  auto r = cli.Post(base + "replan", body.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  std::lock_guard lock(acked.mutex);
  acked.replans[request_id] = {body.dump(), r->body};
}

// A cycle costs about 7 s under AddressSanitizer against 1.5 s in Release; CI runs both builds,
// so the sanitizer build runs fewer (bench/loadtest/sigkill_cycles.sh runs 100).
#if defined(__SANITIZE_ADDRESS__)
constexpr int kDefaultCycles = 3;
#else
constexpr int kDefaultCycles = 10;
#endif

int cycles_from_env() {
  const char* text = std::getenv("WAVERLEY_SIGKILL_CYCLES");
  const int n = text ? std::atoi(text) : 0;
  return n > 0 ? n : kDefaultCycles;
}

TEST(ServerSigkill, CyclesUnderLoadLoseAndFailNothingAcknowledged) {
  TempDb db;
  const ServerConfig config = cycle_config(db.path());
  // The mission the vehicle clients report on, planned before the first kill.
  std::string ready_id;
  nlohmann::json first_task;
  {
    auto [pid, port] = fork_server(config);
    ASSERT_GT(port, 0);
    httplib::Client cli = plain_client(port);
    auto created = cli.Post("/v1/missions", quick_mission().dump(), "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201) << created->body;
    ready_id = nlohmann::json::parse(created->body)["id"];
    auto ready = cli.Get("/v1/missions/" + ready_id + "?wait=30");
    ASSERT_TRUE(ready);
    ASSERT_EQ(nlohmann::json::parse(ready->body)["status"], "ready") << ready->body;
    auto plan = cli.Get("/v1/missions/" + ready_id + "/vehicles/asv-1/plan");
    ASSERT_TRUE(plan);
    const nlohmann::json task = nlohmann::json::parse(plan->body)["vehicle"]["ordered_tasks"].at(0);
    first_task = {{"lat", task["lat"]}, {"lon", task["lon"]}};
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }

  const int cycles = cycles_from_env();
  Acknowledged acked;
  std::atomic<long> counter{0};
  std::mt19937 random(12345);
  std::uniform_int_distribution<int> load_ms(200, 800);
  for (int cycle = 0; cycle < cycles; ++cycle) {
    auto [pid, port] = fork_server(config);  // every client thread is joined: single-threaded
    ASSERT_GT(port, 0) << "cycle " << cycle;
    const bool idle = wait_until_idle(port);
    if (idle) warm_up_replan(port, ready_id, first_task, counter, acked);
    if (!idle || ::testing::Test::HasFatalFailure()) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      FAIL() << "cycle " << cycle << (idle ? ": warm-up replan failed" : ": never idle");
    }
    std::atomic<bool> stop{false};
    std::thread load(
        [&, port = port] { run_load(port, ready_id, first_task, stop, counter, acked); });
    std::this_thread::sleep_for(std::chrono::milliseconds(load_ms(random)));
    kill(pid, SIGKILL);  // requests in flight are cut off: never acknowledged
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status));
    stop = true;
    load.join();
  }

  // A last start on the same file, this time in-process: every acknowledged record is there.
  ServerConfig last = config;
  last.log = [](const std::string&) {};
  Server server(last);
  server.start();
  httplib::Client cli = plain_client(server.port());
  cli.set_read_timeout(60, 0);
  std::size_t lost_missions = 0, failed_missions = 0, lost_samples = 0, lost_replans = 0;
  for (const std::string& id : acked.missions) {
    auto r = cli.Get("/v1/missions/" + id + "?wait=30");
    ASSERT_TRUE(r);
    if (r->status == 404) {
      ++lost_missions;
      continue;
    }
    const nlohmann::json s = nlohmann::json::parse(r->body);
    if (s["status"] != "ready") {
      ++failed_missions;
      ADD_FAILURE() << "acknowledged mission " << id << " is " << s.dump();
    }
  }
  std::set<double> stored;
  for (double since = -1.0;;) {
    auto r = cli.Get("/v1/missions/" + ready_id +
                     "/vehicles/asv-1/telemetry?limit=10000&since=" + std::to_string(since));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const nlohmann::json page = nlohmann::json::parse(r->body);
    for (const auto& sample : page["samples"]) stored.insert(sample["t"].get<double>());
    if (!page["more"].get<bool>() || page["samples"].empty()) break;
    since = page["samples"].back()["t"];
  }
  for (double t : acked.telemetry_t) lost_samples += stored.count(t) ? 0 : 1;
  for (const auto& [request_id, sent] : acked.replans) {
    auto r = cli.Post("/v1/missions/" + ready_id + "/vehicles/asv-1/replan", sent.first,
                      "application/json");
    ASSERT_TRUE(r);
    // Replayed from the store, byte for byte: the acknowledged replan was committed.
    if (r->status != 200 || r->get_header_value("Idempotent-Replay") != "true" ||
        r->body != sent.second) {
      ++lost_replans;
    }
  }
  server.stop();

  std::cout << "sigkill cycles: " << cycles << "; acknowledged missions " << acked.missions.size()
            << " (lost " << lost_missions << ", failed " << failed_missions
            << "); acknowledged telemetry samples " << acked.telemetry_t.size() << " (lost "
            << lost_samples << "); acknowledged replans " << acked.replans.size() << " (lost "
            << lost_replans << ")\nanswers:";
  for (const auto& [what, n] : acked.outcomes) std::cout << ' ' << what << ": " << n << ';';
  std::cout << '\n';
  EXPECT_FALSE(acked.missions.empty());  // the load was real
  EXPECT_FALSE(acked.telemetry_t.empty());
  EXPECT_FALSE(acked.replans.empty());
  EXPECT_EQ(lost_missions, 0u);
  EXPECT_EQ(failed_missions, 0u);
  EXPECT_EQ(lost_samples, 0u);
  EXPECT_EQ(lost_replans, 0u);
}

}  // namespace
}  // namespace waverley::server::testing
