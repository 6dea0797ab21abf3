// The real waverley-loadtest binary against a real server for a couple of seconds: it creates
// its fleet mission, every simulated vehicle posts telemetry and replans, nothing fails, and the
// summary has the figures the benchmark reads; the abusive modes of issue 11 report consistent
// counters (no latencies asserted). Skipped when the bench programs are not built.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>

namespace waverley::server::testing {
namespace {

// Runs the binary with `args` against `server`; its exit status and stdout.
std::pair<int, std::string> run_loadtest(const TestServer& server, const std::string& args) {
  const std::string bin = std::string(WAVERLEY_BIN_DIR) + "/waverley-loadtest";
  const std::string command = bin + " --server http://127.0.0.1:" + std::to_string(server.port()) +
                              " --token " + kOperatorToken + " " + args + " --json 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

bool loadtest_built() {
  return std::filesystem::exists(std::string(WAVERLEY_BIN_DIR) + "/waverley-loadtest");
}

TEST(Loadtest, SmallFleetRunsWithoutErrors) {
  if (!loadtest_built()) GTEST_SKIP() << "waverley-loadtest not built";
  TempDb db;
  TestServer server(db.path());
  const std::string mission_path = db.path() + ".mission.geojson";
  std::ofstream(mission_path) << medium_mission().dump();
  const auto [code, out] =
      run_loadtest(server, "--vehicles 2 --duration 3 --mission " + mission_path);
  std::filesystem::remove(mission_path);
  EXPECT_EQ(code, 0) << out;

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
  // /healthz is probed throughout by default, and nothing abusive was asked for.
  EXPECT_GE(s["healthz"]["probes"].get<int>(), 1);
  EXPECT_EQ(s["healthz"]["failed"], 0) << s["healthz"].dump();
  EXPECT_EQ(s["abuse"]["idle_sockets"]["opened"], 0);
  EXPECT_EQ(s["abuse"]["sse"]["requested"], 0);
}

// Each abusive mode at its smallest beside one vehicle (the test server has 4 HTTP threads, so
// the fleet may well fail here: only the counters are checked, and how they add up).
TEST(Loadtest, AbuseModesAreCountedConsistently) {
  if (!loadtest_built()) GTEST_SKIP() << "waverley-loadtest not built";
  TempDb db;
  TestServer server(db.path());
  const std::string mission_path = db.path() + ".mission.geojson";
  std::ofstream(mission_path) << medium_mission().dump();
  const auto [code, out] = run_loadtest(
      server,
      "--vehicles 1 --duration 3 --idle-sockets 1 --slowloris 1 --slowloris-interval 0.2"
      " --sse 1 --sse-timeout 2 --healthz-interval 0.5 --mission " +
          mission_path);
  std::filesystem::remove(mission_path);
  ASSERT_TRUE(code == 0 || code == 3) << code << " " << out;  // 3: some request failed
  const nlohmann::json s = nlohmann::json::parse(out);
  const nlohmann::json& a = s["abuse"];
  for (const char* kind : {"idle_sockets", "slowloris"}) {
    const nlohmann::json& c = a[kind];
    EXPECT_EQ(c["requested"], 1) << kind;
    EXPECT_GE(c["opened"].get<int>(), 1) << kind << c.dump();
    // Every connection opened was either closed by the server (then reopened) or is open.
    EXPECT_EQ(c["opened"].get<int>(),
              c["closed_by_server"].get<int>() + c["open_at_end"].get<int>())
        << kind << c.dump();
    EXPECT_LE(c["open_at_end"].get<int>(), 1) << kind;
  }
  EXPECT_EQ(a["idle_sockets"]["bytes_sent"], 0);
  EXPECT_GE(a["slowloris"]["bytes_sent"].get<int>(), 1);
  const nlohmann::json& e = a["sse"];
  EXPECT_EQ(e["requested"], 1);
  // One attempt each, and each has exactly one outcome.
  EXPECT_EQ(e["streams"].get<int>() + e["refused"].get<int>() + e["other_status"].get<int>() +
                e["no_answer"].get<int>() + e["failed"].get<int>(),
            1)
      << e.dump();
  EXPECT_LE(e["late_answers"].get<int>(), e["no_answer"].get<int>());
  EXPECT_LE(e["ended"].get<int>(), e["streams"].get<int>());
  const nlohmann::json& h = s["healthz"];
  EXPECT_GE(h["probes"].get<int>(), 1);
  EXPECT_EQ(h["ok"].get<int>() + h["failed"].get<int>(), h["probes"].get<int>()) << h.dump();
}

// Bad values are refused with the option's name, before anything is sent (exit 2).
TEST(Loadtest, InvalidAbuseOptionsAreRefused) {
  if (!loadtest_built()) GTEST_SKIP() << "waverley-loadtest not built";
  const std::string bin = std::string(WAVERLEY_BIN_DIR) + "/waverley-loadtest";
  for (const std::string args :
       {"--idle-sockets -1", "--slowloris x", "--slowloris-interval 0", "--sse 10001",
        "--sse-timeout 0", "--healthz-interval -1", "--healthz-timeout 0", "--server localhost:1",
        "--server https://h:1 --sse 1"}) {
    const std::string command = bin + " --token t " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string out;
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
    const int status = pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 2) << args << ": " << out;
    const std::string option = args.substr(0, args.find(' '));
    EXPECT_NE(out.find(option.substr(0, 8)), std::string::npos) << args << ": " << out;
  }
}

}  // namespace
}  // namespace waverley::server::testing
