// Forecast-triggered recourse end to end: the real `waverley sim` flies the low-charge medium
// example into a wind its plan did not know, without and with the physics forecaster, and the
// forecast's recourse comes earlier, its event saying so.
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <optional>
#include <sstream>
#include <string>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;

// The first event of `kind` the run printed on stderr.
std::optional<nlohmann::json> first_event(const CommandRun& r, const std::string& kind) {
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.front() != '{') continue;
    const auto e = nlohmann::json::parse(line, nullptr, false);
    if (e.is_object() && e.value("kind", "") == kind) return e;
  }
  return std::nullopt;
}

CommandRun fly(const std::string& args) {
  return run("sim --mission " + std::string(WAVERLEY_SOURCE_DIR) +
             "/examples/missions/waverley-medium-low-charge.geojson --samples 500 "
             "--scenarios 200 " +
             args);
}

// The same flight without and with the forecaster: the recourse `kind`, earlier with it.
void expect_earlier_on_the_forecast(const std::string& args, const std::string& kind) {
  const CommandRun measured = fly(args);
  ASSERT_EQ(measured.status, 0) << measured.err;
  const CommandRun forecast = fly(args + " --forecaster physics");
  ASSERT_EQ(forecast.status, 0) << forecast.err;
  const auto m = first_event(measured, kind);
  const auto f = first_event(forecast, kind);
  ASSERT_TRUE(m.has_value()) << measured.err;
  ASSERT_TRUE(f.has_value()) << forecast.err;
  EXPECT_FALSE(m->value("forecast", false)) << *m;
  EXPECT_TRUE(f->value("forecast", false)) << *f;
  EXPECT_GT(f->value("forecast_energy_j", 0.0), 0.0) << *f;
  EXPECT_GT(f->value("forecast_horizon_s", 0.0), 0.0) << *f;
  EXPECT_LT(f->at("t").get<double>(), m->at("t").get<double>()) << *m << "\n" << *f;
}

// The belief checks' safe return and its forecast twin.
TEST(ForecastRecourse, ReturnsHomeEarlierOnTheForecastBattery) {
  expect_earlier_on_the_forecast("--wind 9,0,1.0 --delta-p -1", "return_home");
}

TEST(ForecastRecourse, AsksForAReplanEarlierOnTheForecastPlan) {
  // The paper's plan survival S_p and its forecast twin.
  expect_earlier_on_the_forecast("--checks paper --wind 9,0,1.0", "replan_requested");
}

TEST(ForecastRecourse, SkipsEarlierWhenTheForecastTaskCheckIsOn) {
  expect_earlier_on_the_forecast(
      "--checks paper --wind 8,0,1.0 --delta-t 0.5 --delta-p -1 --forecast-delta-t 0.5",
      "task_skipped");
}

TEST(ForecastRecourse, RefusesAForecasterThatIsNotOne) {
  const CommandRun r = fly("--forecaster " + std::string(WAVERLEY_SOURCE_DIR) + "/README.md");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--forecaster"), std::string::npos) << r.err;
}

TEST(ForecastRecourse, TheAgentProgramTakesTheSameOptions) {
  const CommandRun r = run("--help", "waverley-agent");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--forecaster", "--forecast-horizon", "--forecast-delta-b"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << r.out;
  }
}

}  // namespace
