// The real `waverley sim` binary on the medium example: --help, the summary JSON on stdout and
// the logs --out writes, and a bad --wind exiting 2 naming the option.
#include "../support/temp_dir.hpp"
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;
using waverley::cli::testing::slurp;
using waverley::testing::TempDir;

namespace fs = std::filesystem;

std::vector<std::string> lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string medium() {
  return std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-medium.geojson";
}

TEST(SimCommand, HelpExitsZeroAndListsTheThresholds) {
  const CommandRun r = run("sim --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--delta-p"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--wind"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
}

TEST(SimCommand, PrintsTheSummaryAndWritesTheLogs) {
  TempDir out;
  const CommandRun r = run("sim --mission " + medium() +
                           " --samples 500 --scenarios 200 --quiet --out " + out.path().string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  for (const char* key : {"tasks_completed", "tasks_skipped", "reward", "energy_planned_j",
                          "energy_used_j", "replans", "returned_home", "stranded", "events"}) {
    EXPECT_TRUE(summary.contains(key)) << key << "\n" << r.out;
  }
  EXPECT_TRUE(summary["tasks_completed"].is_array());
  EXPECT_TRUE(summary["tasks_skipped"].is_array());
  EXPECT_TRUE(summary["events"].is_object());
  EXPECT_TRUE(summary["returned_home"].is_boolean());
  EXPECT_NE(summary["returned_home"].get<bool>(), summary["stranded"].get<bool>());
  EXPECT_GT(summary["energy_planned_j"].get<double>(), 0.0);
  EXPECT_GT(summary["energy_used_j"].get<double>(), 0.0);
  EXPECT_EQ(summary["events"].value("plan_started", 0), 1) << summary["events"];
  EXPECT_EQ(summary["events"].value("task_done", 0),
            static_cast<int>(summary["tasks_completed"].size()));
  EXPECT_EQ(summary.value("vehicle", ""), "asv-1");
  // --quiet: no events on stderr.
  EXPECT_EQ(r.err.find("\"kind\""), std::string::npos) << r.err;

  const auto csv = lines(out.path() / "timeseries.csv");
  ASSERT_GE(csv.size(), 2u);
  EXPECT_EQ(csv[0].rfind("t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,duty_0,", 0), 0u) << csv[0];
  EXPECT_NE(csv[0].find(",V,I,P,E,S_b,S_p,S_t,from_x,from_y,target_x,target_y,target_psi,wind_x,"
                        "wind_y,mode,task"),
            std::string::npos)
      << csv[0];
  const auto events = lines(out.path() / "events.jsonl");
  ASSERT_FALSE(events.empty());
  int task_done = 0;
  for (const std::string& line : events) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_TRUE(e.contains("kind")) << line;
    if (e.value("kind", "") == "task_done") ++task_done;
  }
  EXPECT_EQ(nlohmann::json::parse(events.front())["kind"], "plan_started");
  EXPECT_EQ(task_done, summary["events"].value("task_done", 0));
  const auto written = nlohmann::json::parse(slurp(out.path() / "summary.json"));
  EXPECT_EQ(written["tasks_completed"], summary["tasks_completed"]);
  EXPECT_EQ(written["returned_home"], summary["returned_home"]);
}

TEST(SimCommand, WindWithoutDirectionExitsTwoNamingWind) {
  const CommandRun r =
      run("sim --mission " + medium() + " --samples 500 --scenarios 200 --quiet --wind 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("--wind"), std::string::npos) << r.err;
}

}  // namespace
