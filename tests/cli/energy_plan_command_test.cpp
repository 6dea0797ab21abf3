// The real `waverley` binary on the example missions: `energy` writes a well-formed matrix,
// `plan` a plan within budget, and bad input exits 2 naming the field, with nothing on stdout.
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;
using waverley::cli::testing::slurp;

std::string example(const std::string& name) {
  return std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/" + name;
}

TEST(EnergyCommand, WritesTheMatrixOfTheCloseMission) {
  const CommandRun r = run("energy --mission " + example("waverley-close.geojson") +
                           " --samples 300 --scenarios 100 --threads 2");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& nodes = j.at("nodes");
  ASSERT_GE(nodes.size(), 9u);
  EXPECT_EQ(nodes[0], "home");
  const std::size_t n = nodes.size();
  ASSERT_EQ(j.at("mean_j").size(), n);
  ASSERT_EQ(j.at("std_j").size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(j["mean_j"][i][i].get<double>(), 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      if (k != i) {
        EXPECT_GT(j["mean_j"][i][k].get<double>(), 0.0);
      }
    }
  }
  EXPECT_EQ(j.at("scenarios"), 100);
  EXPECT_EQ(j.at("samples"), 300);
  EXPECT_EQ(j.at("normality").at("legs_tested").get<std::size_t>(), n * (n - 1));
  EXPECT_GT(j.at("optimal_cruise_speed").at("speed_mps").get<double>(), 0.0);
}

TEST(EnergyCommand, OutFileAndSeedReproduce) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string a = (dir / "waverley_energy_a.json").string();
  const std::string b = (dir / "waverley_energy_b.json").string();
  const std::string common = "energy --mission " + example("waverley-close.geojson") +
                             " --samples 200 --scenarios 50 --seed 5 --out ";
  ASSERT_EQ(run(common + a + " --threads 1").status, 0);
  ASSERT_EQ(run(common + b + " --threads 2").status, 0);
  auto ja = nlohmann::json::parse(slurp(a)), jb = nlohmann::json::parse(slurp(b));
  EXPECT_EQ(ja["mean_j"], jb["mean_j"]);
  EXPECT_EQ(ja["std_j"], jb["std_j"]);
}

TEST(PlanCommand, PlansTheMediumMissionWithinBudget) {
  const CommandRun r = run("plan --mission " + example("waverley-medium.geojson") +
                           " --vessel waverley-asv --samples 500 --scenarios 200 --time-limit 0.5");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j.at("vehicles").empty());
  for (const auto& v : j["vehicles"]) {
    EXPECT_LE(v.at("energy_mean_j").get<double>(), v.at("budget_j").get<double>() * (1 + 1e-9));
  }
  EXPECT_GT(j.at("reward").get<double>(), 0.0);
  EXPECT_LE(j.at("reward").get<double>(), j.at("reward_available").get<double>());
}

TEST(PlanCommand, BadMissionNamesTheFieldAndPrintsNothing) {
  const auto path = std::filesystem::temp_directory_path() / "waverley_bad_mission.json";
  {
    std::ofstream out(path);
    out << R"({"version": 1, "home": {"lat": -41.43, "lon": 147.18},
               "tasks": [{"id": "a", "position": {"lat": 95.0, "lon": 147.18}, "reward": 1}]})";
  }
  const CommandRun r = run("plan --vessel waverley-asv --mission " + path.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("/tasks/0/position/lat"), std::string::npos) << r.err;
}

TEST(PlanCommand, MissingFileAndHelp) {
  EXPECT_EQ(run("plan --mission /nonexistent/mission.json").status, 2);
  EXPECT_EQ(run("plan --help").status, 0);
  EXPECT_EQ(run("energy --help").status, 0);
}

}  // namespace
