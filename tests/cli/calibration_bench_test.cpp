// `waverley-bench calibration` at small N: the report is well formed (every planned task and the
// route have figures in range, both weather cases, the PIT plots written). Whether the targets
// are met is the benchmark's to measure (docs/performance.md), not a test's.
#include "../support/temp_dir.hpp"
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace waverley::cli {
namespace {

using testing::run;

TEST(CalibrationBench, WritesAWellFormedReport) {
  if (!std::filesystem::exists(std::string(WAVERLEY_BIN_DIR) + "/waverley-bench")) {
    GTEST_SKIP() << "waverley-bench is not built (WAVERLEY_BUILD_BENCH=OFF)";
  }
  const waverley::testing::TempDir dir;
  std::filesystem::create_directories(dir.path());
  const std::string report = (dir.path() / "report.json").string();
  const auto r = run("calibration --missions close --flights 4 --reward-flights 2 --out " + report +
                         " --svg-dir " + dir.path().string(),
                     "waverley-bench");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("close:"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("4/4 flights"), std::string::npos) << "progress is shown";

  const nlohmann::json j = nlohmann::json::parse(testing::slurp(report));
  ASSERT_EQ(j["missions"].size(), 1u);
  const nlohmann::json& m = j["missions"][0];
  EXPECT_EQ(m["mode"], "flight");
  EXPECT_GT(m["tasks_planned"].get<int>(), 0);
  EXPECT_GT(m["planning_s"].get<double>(), 0.0);
  for (const char* weather : {"forecast", "drift"}) {
    SCOPED_TRACE(weather);
    const nlohmann::json& cal = m[weather]["calibration"];
    EXPECT_EQ(cal["flights"], 4);
    // One row per planned task, then "all tasks" and "route".
    ASSERT_EQ(cal["targets"].size(), m["tasks_planned"].get<std::size_t>() + 2);
    EXPECT_EQ(cal["targets"].back()["target"], "route");
    for (const nlohmann::json& t : cal["targets"]) {
      SCOPED_TRACE(t["target"].get<std::string>());
      const int n = t["flights"];
      int binned = 0;
      for (int count : t["pit_histogram"]) binned += count;
      EXPECT_EQ(binned, n);
      EXPECT_EQ(t["pit_histogram"].size(), 10u);
      if (n == 0) continue;
      EXPECT_GT(t["median_ratio"].get<double>(), 0.0);
      for (const char* level : {"50", "90", "95"}) {
        EXPECT_GE(t["coverage"][level].get<double>(), 0.0);
        EXPECT_LE(t["coverage"][level].get<double>(), 1.0);
      }
      EXPECT_LE(t["coverage"]["50"].get<double>(), t["coverage"]["95"].get<double>());
    }
    const nlohmann::json& ops = m[weather]["operations"];
    EXPECT_EQ(ops["flights"], 2);
    EXPECT_GE(ops["reward_mean"].get<double>(), 0.0);
    EXPECT_LE(ops["reward_mean"].get<double>(), m["reward_planned"].get<double>() + 1e-9);
    const std::string svg =
        testing::slurp((dir.path() / ("pit-close-" + std::string(weather) + ".svg")).string());
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("route"), std::string::npos);
  }
}

TEST(CalibrationBench, NamesAnUnknownMission) {
  if (!std::filesystem::exists(std::string(WAVERLEY_BIN_DIR) + "/waverley-bench")) {
    GTEST_SKIP() << "waverley-bench is not built (WAVERLEY_BUILD_BENCH=OFF)";
  }
  const auto r = run("calibration --missions nowhere --flights 1", "waverley-bench");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace waverley::cli
