// The real waverley-loadtest binary against a real server for a couple of seconds: it creates
// its fleet mission, every simulated vehicle posts telemetry and replans, nothing fails, and the
// summary has the figures the benchmark reads. Skipped when the bench programs are not built.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>

namespace waverley::server::testing {
namespace {

TEST(Loadtest, SmallFleetRunsWithoutErrors) {
  const std::string bin = std::string(WAVERLEY_BIN_DIR) + "/waverley-loadtest";
  if (!std::filesystem::exists(bin)) GTEST_SKIP() << bin << " not built";
  TempDb db;
  TestServer server(db.path());
  const std::string mission_path = db.path() + ".mission.geojson";
  std::ofstream(mission_path) << medium_mission().dump();

  const std::string command = bin + " --server http://127.0.0.1:" + std::to_string(server.port()) +
                              " --token " + kOperatorToken + " --vehicles 2 --duration 3" +
                              " --mission " + mission_path + " --json 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  std::filesystem::remove(mission_path);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;

  const nlohmann::json s = nlohmann::json::parse(out);
  EXPECT_EQ(s["vehicles"], 2);
  EXPECT_EQ(s["errors"], 0) << s.dump(2);
  EXPECT_TRUE(s["failures"].empty()) << s.dump(2);
  EXPECT_GT(s["initial_planning"]["total_s"].get<double>(), 0.0);
  const auto& telemetry = s["endpoints"]["POST /v1/missions/{id}/vehicles/{vid}/telemetry"];
  const auto& replan = s["endpoints"]["POST /v1/missions/{id}/vehicles/{vid}/replan"];
  EXPECT_GE(telemetry["requests"].get<int>(), 2);  // each vehicle posts at once, then at 1 Hz
  EXPECT_GE(replan["requests"].get<int>(), 2);
  EXPECT_TRUE(replan["p99_ms"].is_number());
  EXPECT_TRUE(s["replan_p50_over_initial"].is_number());

  // What the vehicles posted is in the store: one sample per telemetry request.
  const std::string id = s["mission"];
  std::size_t stored = 0;
  for (const char* vehicle : {"asv-1", "asv-2"}) {
    auto r = server.client().Get("/v1/missions/" + id + "/vehicles/" + vehicle + "/telemetry");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    stored += body_json(r)["samples"].size();
  }
  EXPECT_EQ(stored, telemetry["requests"].get<std::size_t>());
}

}  // namespace
}  // namespace waverley::server::testing
