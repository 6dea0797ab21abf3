// Runs the real `waverley` binary for fit-power and cruise-speed: JSON on stdout, --help exits 0,
// bad input exits 2 with the offending field named on stderr.
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using waverley::cli::testing::CommandRun;

CommandRun run_waverley(const std::string& args) { return waverley::cli::testing::run(args); }

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("waverley_cli_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(FitPowerCommand, FitsTheT200TableWithinFivePercent) {
  const CommandRun r = run_waverley("fit-power --table t200-12v");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_LT(j.at("max_relative_error").get<double>(), 0.05);
  EXPECT_LE(j.at("rms_relative_error").get<double>(), j.at("max_relative_error").get<double>());
  EXPECT_GT(j.at("k_reverse").get<double>(), j.at("k_forward").get<double>());
  EXPECT_NEAR(j.at("exponent").get<double>(), 1.5, 0.1);
  EXPECT_EQ(j.at("dead_band_n").get<double>(), 0.0);
  EXPECT_EQ(j.at("residuals").size(), 6u);
  EXPECT_EQ(j.at("power").at("k_forward"), j.at("k_forward"));

  // The ASV preset ships exactly this fit.
  std::ifstream preset(std::string(WAVERLEY_SOURCE_DIR) + "/examples/vessels/waverley-asv.json");
  const auto asv = nlohmann::json::parse(preset);
  for (const auto& t : asv.at("thrusters")) {
    EXPECT_NEAR(t.at("power").at("k_forward").get<double>(), j.at("k_forward").get<double>(), 1e-5);
    EXPECT_NEAR(t.at("power").at("exponent").get<double>(), j.at("exponent").get<double>(), 1e-5);
  }
}

TEST(FitPowerCommand, FixedExponentDeadBandAndCsv) {
  const auto csv = write_temp("table.csv",
                              "thrust_n,power_w\n# bollard test 2024\n2.0,2.4\n10.0,27.0\n"
                              "20.0,76.0\n-8.0,30.0\n");
  const CommandRun r =
      run_waverley("fit-power --table " + csv.string() + " --fix-exponent 1.5 --dead-band 0.5");
  std::filesystem::remove(csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("exponent").get<double>(), 1.5);
  EXPECT_FALSE(j.at("exponent_fitted").get<bool>());
  EXPECT_EQ(j.at("dead_band_n").get<double>(), 0.5);
  EXPECT_EQ(j.at("rows").get<int>(), 4);
  EXPECT_NEAR(j.at("k_forward").get<double>(), 0.85, 0.05);
}

TEST(FitPowerCommand, BadInputExitsTwoNamingTheField) {
  const auto csv = write_temp("bad.csv", "3.0,5.0\n8.0,-2.0\n12.0,40.0\n");
  CommandRun r = run_waverley("fit-power --table " + csv.string());
  std::filesystem::remove(csv);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/table/1/power_w"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no partial JSON on failure";

  r = run_waverley("fit-power --dead-band -1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--dead-band"), std::string::npos) << r.err;

  r = run_waverley("fit-power --fix-exponent 7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--fix-exponent"), std::string::npos) << r.err;

  r = run_waverley("fit-power --table /nonexistent/table.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--table"), std::string::npos) << r.err;
}

TEST(CruiseSpeedCommand, PrintsTheOptimumAndATable) {
  for (const std::string vessel : {"waverley-asv", "otter"}) {
    const CommandRun r = run_waverley("cruise-speed --vessel " + vessel);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const double u = j.at("speed_mps").get<double>();
    const double jm = j.at("energy_per_m_j").get<double>();
    EXPECT_EQ(j.at("vessel").get<std::string>(), vessel);
    EXPECT_FALSE(j.at("at_bound").get<bool>());
    EXPECT_NEAR(jm, j.at("total_w").get<double>() / u, 1e-9 * jm);
    EXPECT_NEAR(j.at("total_w").get<double>(),
                j.at("propulsion_w").get<double>() + j.at("hotel_w").get<double>(), 1e-9);
    const auto& table = j.at("table");
    ASSERT_GE(table.size(), 5u);
    for (const auto& row : table) {
      EXPECT_GE(row.at("energy_per_m_j").get<double>(), jm * (1.0 - 1e-7));
      EXPECT_GE(row.at("relative_to_optimum").get<double>(), 1.0 - 1e-7);
    }
    EXPECT_GE(j.at("set_point").at("energy_per_m_j").get<double>(), jm);
  }
}

TEST(CruiseSpeedCommand, BadInputExitsTwoNamingTheField) {
  CommandRun r = run_waverley("cruise-speed --vessel no-such-vessel");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no-such-vessel"), std::string::npos) << r.err;

  std::ifstream preset(std::string(WAVERLEY_SOURCE_DIR) + "/examples/vessels/waverley-asv.json");
  auto asv = nlohmann::json::parse(preset);
  asv["hull"]["mass_kg"] = -3.0;
  const auto file = write_temp("bad-vessel.json", asv.dump());
  r = run_waverley("cruise-speed --vessel " + file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/hull/mass_kg"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = run_waverley("cruise-speed --vessel otter --min-speed 2 --max-speed 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--max-speed"), std::string::npos) << r.err;

  r = run_waverley("cruise-speed");  // --vessel is required
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--vessel"), std::string::npos) << r.err;
}

TEST(EnergyCommands, HelpExitsZero) {
  for (const std::string command : {"fit-power", "cruise-speed"}) {
    const CommandRun r = run_waverley(command + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("--"), std::string::npos) << command;
  }
}

}  // namespace
