// POST /v1/energy and POST /v1/solve: the CLI's documents for the same input, operator only,
// bad input named, limits applied, and one computation at a time without starving reads.
#include "test_server.hpp"
#include "waverley/energy_model/energy_document.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/flight_model/mode_matrix.hpp"
#include "waverley/planner/solve_json.hpp"
#include "waverley/server/missions.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <optional>

namespace waverley::server::testing {
namespace {

using nlohmann::json;

// A small mission: 6 tasks of the medium example, 300 samples.
json small_mission() {
  json m = medium_mission();
  m["features"].erase(m["features"].begin() + 7, m["features"].end());
  m["planner"] = {{"samples", 300}, {"scenarios", 20}, {"time_limit_s", 0.3}};
  return m;
}

// 6 nodes, 2 vehicles: small enough for the exact DP, so the answer is deterministic.
json small_instance() {
  json cost = json::array();
  const double x[] = {0, 10, 20, 0, 10, 20};
  const double y[] = {0, 0, 0, 10, 10, 10};
  for (int i = 0; i < 6; ++i) {
    json row = json::array();
    for (int j = 0; j < 6; ++j) row.push_back(std::hypot(x[i] - x[j], y[i] - y[j]));
    cost.push_back(row);
  }
  return {{"start", 0},
          {"end", 0},
          {"rewards", {0, 3, 5, 2, 4, 9}},
          {"budgets", {45, 30}},
          {"cost", cost}};
}

json without(json j, const char* key) {
  j.erase(key);
  return j;
}

// Runs the real `waverley` binary when it has been built; nullopt otherwise.
std::optional<json> run_cli(const std::string& args) {
  const std::string bin = std::string(WAVERLEY_BIN_DIR) + "/waverley";
  if (!std::filesystem::exists(bin)) return std::nullopt;
  FILE* pipe = popen((bin + " " + args + " 2>/dev/null").c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << args;
  return json::parse(out);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

// The status and JSON body of `client`'s POST of `body` to `target`.
std::pair<int, json> post_for_json(httplib::Client& client, const std::string& target,
                                   const std::string& body) {
  auto r = client.Post(target, body, "application/json");
  EXPECT_TRUE(r);
  if (!r) return {0, nullptr};
  return {r->status, json::parse(r->body, nullptr, false)};
}

// The CLI, when built, prints `got` (but for its `varying` member) for `body` written to a
// temporary `file`: `command` is the CLI's arguments with FILE where the file goes.
void expect_cli_prints(const json& got, const char* varying, const std::string& command,
                       const std::string& file, const std::string& body) {
  const std::string path = write_temp(file, body);
  std::string args = command;
  args.replace(args.find("FILE"), 4, path);
  if (auto cli = run_cli(args)) {
    EXPECT_EQ(without(got, varying), without(*cli, varying));
  }
  std::filesystem::remove(path);
}

// The status and the `error` member of the answer.
std::pair<int, json> error_of(httplib::Client& client, const std::string& target,
                              const std::string& body) {
  auto [status, answer] = post_for_json(client, target, body);
  return {status, answer.is_object() ? answer["error"] : json()};
}

TEST(ServerTools, EnergyGivesTheCliDocument) {
  TempDb db;
  TestServer server(db.path());
  const json mission = small_mission();
  auto op = server.client();
  const auto [status, got] = post_for_json(op, "/v1/energy", mission.dump());
  ASSERT_EQ(status, 200) << got;
  EXPECT_EQ(got["vehicle"], "asv-1");
  EXPECT_EQ(got["nodes"].size(), 7u);
  EXPECT_FALSE(got.contains("scenarios_j"));

  // The library call the CLI makes, in-process.
  const protocol::Mission m = parse_mission_body(mission.dump());
  const json expected = energy::energy_document(m, 0, flight::build_mission_matrix(m, 0), false);
  EXPECT_EQ(without(got, "timings"), without(expected, "timings"));

  // And the CLI itself, when built.
  expect_cli_prints(got, "timings", "energy --mission FILE", "waverley-tools-test-mission.geojson",
                    mission.dump());

  // ?scenarios=1 adds the scenario vectors, ?vehicle by id or index.
  auto s = server.client().Post("/v1/energy?scenarios=1&vehicle=asv-1", mission.dump(),
                                "application/json");
  ASSERT_EQ(s->status, 200) << s->body;
  const json with = body_json(s);
  ASSERT_TRUE(with.contains("scenarios_j"));
  EXPECT_EQ(with["scenarios_j"].size(), 7u);
  EXPECT_EQ(with["scenarios_j"][0][1].size(), 20u);
  EXPECT_EQ(
      server.client().Post("/v1/energy?vehicle=0", mission.dump(), "application/json")->status,
      200);
}

TEST(ServerTools, EnergyRejectsBadInputNamingTheField) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  auto [status, e] = error_of(cli, "/v1/energy", "{oops");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["code"], "parse_error");

  json bad = small_mission();
  bad["features"][2]["properties"]["reward"] = "lots";
  std::tie(status, e) = error_of(cli, "/v1/energy", bad.dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "/features/2/properties/reward");

  json big = small_mission();
  big["planner"]["samples"] = 1000000;
  std::tie(status, e) = error_of(cli, "/v1/energy", big.dump());
  EXPECT_EQ(status, 413);
  EXPECT_EQ(e["field"], "/planner/samples");

  // Within the mission limits but too much Monte Carlo work for a stateless request.
  json wide = small_mission();
  for (int k = 0; k < 100; ++k) {
    json f = wide["features"][1];
    f["properties"]["id"] = "extra" + std::to_string(k);
    f["geometry"]["coordinates"][0] = f["geometry"]["coordinates"][0].get<double>() + 1e-5 * k;
    wide["features"].push_back(f);
  }
  wide["planner"]["samples"] = 100000;
  std::tie(status, e) = error_of(cli, "/v1/energy", wide.dump());
  EXPECT_EQ(status, 413);
  EXPECT_EQ(e["field"], "/planner/samples");

  std::tie(status, e) = error_of(cli, "/v1/energy?vehicle=asv-9", small_mission().dump());
  EXPECT_EQ(status, 404);
  EXPECT_EQ(e["field"], "?vehicle");
  std::tie(status, e) = error_of(cli, "/v1/energy?scenarios=maybe", small_mission().dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "?scenarios");

  // Operator only.
  auto v =
      server.client(kVehicleToken).Post("/v1/energy", small_mission().dump(), "application/json");
  EXPECT_EQ(v->status, 403);
  EXPECT_EQ(
      server.client("").Post("/v1/solve", small_instance().dump(), "application/json")->status,
      401);
}

TEST(ServerTools, SolveGivesTheCliDocument) {
  TempDb db;
  TestServer server(db.path());
  const json instance = small_instance();
  auto op = server.client();
  const auto [status, got] = post_for_json(op, "/v1/solve?seed=3", instance.dump());
  ASSERT_EQ(status, 200) << got;
  EXPECT_EQ(got["status"], "optimal");
  EXPECT_EQ(got["routes"].size(), 2u);

  solver::SolverOptions options;
  options.seed = 3;
  const json expected =
      json::parse(planner::to_json(planner::solve_instance(
                                       planner::parse_matrix_instance(instance.dump()), options))
                      .dump());
  EXPECT_EQ(without(got, "seconds"), without(expected, "seconds"));

  expect_cli_prints(got, "seconds", "solve FILE --seed 3", "waverley-tools-test-instance.json",
                    instance.dump());
}

TEST(ServerTools, SolveRejectsBadInputAndLimits) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  json ragged = small_instance();
  ragged["cost"][1].erase(0);
  auto [status, e] = error_of(cli, "/v1/solve", ragged.dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "/cost/1");

  std::tie(status, e) = error_of(cli, "/v1/solve", R"({"start": 0, "start": 1})");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["code"], "parse_error");
  EXPECT_EQ(e["field"], "/start");  // the repeated key

  json unknown = small_instance();
  unknown["colour"] = "red";
  std::tie(status, e) = error_of(cli, "/v1/solve", unknown.dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "/colour");

  std::tie(status, e) = error_of(cli, "/v1/solve?time_limit=1000", small_instance().dump());
  EXPECT_EQ(status, 413);
  EXPECT_EQ(e["field"], "?time_limit");
  std::tie(status, e) = error_of(cli, "/v1/solve?time_limit=-1", small_instance().dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "?time_limit");
  std::tie(status, e) = error_of(cli, "/v1/solve?seed=x", small_instance().dump());
  EXPECT_EQ(status, 400);
  EXPECT_EQ(e["field"], "?seed");

  json many = small_instance();
  many["budgets"] = json::array();
  for (int v = 0; v < 17; ++v) many["budgets"].push_back(10);
  std::tie(status, e) = error_of(cli, "/v1/solve", many.dump());
  EXPECT_EQ(status, 413);
  EXPECT_EQ(e["field"], "/budgets");
}

// While one tool computation runs, another gets 503 queue_full at once and mission reads
// keep being answered.
TEST(ServerTools, OneComputationAtATimeAndReadsStillServed) {
  TempDb db;
  TestServer server(db.path());
  auto created = server.client().Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_EQ(created->status, 201);
  const std::string id = body_json(created)["id"];

  json heavy = medium_mission();
  // Heavy enough to hold the slot for a second (Release) to several (sanitizers), well inside
  // the client's 30 s timeout under the sanitizers.
  heavy["planner"] = {{"samples", 30000}, {"scenarios", 10}};
  std::atomic<bool> done{false};
  auto first = std::async(std::launch::async, [&] {
    // It may itself arrive while one of the small solves below holds the slot: retry those.
    int status = 503;
    while (status == 503) {
      auto r = server.client().Post("/v1/energy", heavy.dump(), "application/json");
      status = r ? r->status : -1;
    }
    done = true;
    return status;
  });
  int busy = 0, reads = 0;
  while (!done) {
    auto r = server.client().Post("/v1/solve", small_instance().dump(), "application/json");
    ASSERT_TRUE(r);
    if (r->status == 503) {
      ++busy;
      EXPECT_EQ(body_json(r)["error"]["code"], "queue_full");
      EXPECT_FALSE(r->get_header_value("Retry-After").empty());
      auto s = server.client().Get("/v1/missions/" + id);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->status, 200);
      ++reads;
    } else {
      EXPECT_EQ(r->status, 200) << r->body;  // before the heavy one took the slot
    }
  }
  EXPECT_EQ(first.get(), 200);
  EXPECT_GT(busy, 0) << "the heavy request never held the slot while others asked";
  EXPECT_EQ(reads, busy);
  // Free again.
  EXPECT_EQ(server.client().Post("/v1/solve", small_instance().dump(), "application/json")->status,
            200);
}

}  // namespace
}  // namespace waverley::server::testing
