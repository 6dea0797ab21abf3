// Legs from an arbitrary point (replan start legs): a row from a node's own position reproduces
// that node's matrix row (exact matrix: same draws, same arithmetic), scenario vectors included,
// in both trajectory modes; fewer draws keep the scenario vectors; a point between nodes gives
// legs between those of its neighbours.
#include "waverley/energy_model/leg_row.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace waverley::energy {
namespace {

protocol::Environment windy() {
  protocol::Environment env;
  env.wind_speed_mps = 3.0;
  env.wind_from_deg = 250.0;
  env.gust_mps = 1.0;
  env.current_speed_mps = 0.05;
  env.current_to_deg = 160.0;
  return env;
}

std::vector<MatrixNode> nodes() {
  std::vector<MatrixNode> out{{"home", {0, 0}, 0}};
  const double lengths[] = {6, 14, 23, 35, 47};
  for (int k = 0; k < 5; ++k) {
    const double a = 1.1 * k + 0.2;
    out.push_back({"t" + std::to_string(k),
                   {lengths[k] * std::cos(a), lengths[k] * std::sin(a)},
                   k == 2 ? 20.0 : 0.0});  // t2 is a hold task
  }
  return out;
}

ScenarioMatrixOptions exact_options() {
  ScenarioMatrixOptions o;
  o.samples = 300;
  o.scenarios = 120;
  o.seed = 11;
  o.threads = 2;
  o.tabulate_headings = false;
  return o;
}

class LegRowModes : public ::testing::TestWithParam<protocol::TrajectoryMode> {};

TEST_P(LegRowModes, RowFromANodeEqualsThatRowOfTheExactMatrix) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  protocol::PlannerOptions planner;
  planner.mode = GetParam();
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, planner);
  const ScenarioMatrixOptions options = exact_options();
  const auto n = nodes();
  const ScenarioMatrix m = build_scenario_matrix(n, vessel, windy(), trajectory, options);
  LegRowOptions row_options;
  row_options.samples = options.samples;  // every draw of the matrix
  row_options.threads = 2;
  row_options.time_step_s = trajectory.time_step_s;  // the matrix's step: exact reproduction
  const LegRowBuilder builder(n, vessel, windy(), trajectory, options, row_options);
  ASSERT_EQ(builder.samples(), options.samples);
  for (int i = 0; i < m.size(); ++i) {
    const LegRow row = builder.row(n[static_cast<std::size_t>(i)].position);
    ASSERT_EQ(row.scenarios, m.scenarios());
    ASSERT_EQ(row.mean_j.size(), n.size());
    for (int j = 0; j < m.size(); ++j) {
      if (j == i) continue;
      EXPECT_NEAR(row.mean_j[j], m.mean(i, j), 1e-9 * m.mean(i, j)) << i << "->" << j;
      EXPECT_NEAR(row.std_j[j], m.stddev(i, j), 1e-9 * m.mean(i, j)) << i << "->" << j;
      const float* a = row.scenario_row(j);
      const float* b = m.scenario_row(i, j);
      for (int s = 0; s < m.scenarios(); ++s) {
        ASSERT_FLOAT_EQ(a[s], b[s]) << i << "->" << j << " scenario " << s;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, LegRowModes,
                         ::testing::Values(protocol::TrajectoryMode::kPaper,
                                           protocol::TrajectoryMode::kRealistic));

TEST(LegRow, CoarseRealisticStepStaysWithinAPercentOfTheExactLegs) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  protocol::PlannerOptions planner;
  planner.mode = protocol::TrajectoryMode::kRealistic;
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, planner);
  const ScenarioMatrixOptions options = exact_options();
  const auto n = nodes();
  const ScenarioMatrix m = build_scenario_matrix(n, vessel, windy(), trajectory, options);
  LegRowOptions coarse;
  coarse.samples = options.samples;
  const LegRowBuilder builder(n, vessel, windy(), trajectory, options, coarse);  // 0.5 s steps
  double worst = 0.0;
  for (int i = 0; i < m.size(); ++i) {
    const LegRow row = builder.row(n[static_cast<std::size_t>(i)].position);
    for (int j = 0; j < m.size(); ++j) {
      if (j == i) continue;
      const double rel = std::abs(row.mean_j[j] - m.mean(i, j)) / m.mean(i, j);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 0.01) << i << "->" << j;
      EXPECT_NEAR(row.std_j[j], m.stddev(i, j), 0.05 * m.stddev(i, j)) << i << "->" << j;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("coarse realistic row: worst relative error of a leg mean %.2e\n", worst);
}

TEST(LegRow, FewerDrawsKeepTheScenarioVectorsAndStayClose) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, {});
  ScenarioMatrixOptions options = exact_options();
  options.samples = 2000;
  options.scenarios = 100;
  const auto n = nodes();
  const ScenarioMatrix m = build_scenario_matrix(n, vessel, windy(), trajectory, options);
  LegRowOptions few;
  few.samples = 400;
  const LegRow row = build_leg_row(n[3].position, n, vessel, windy(), trajectory, options, few);
  EXPECT_EQ(row.samples, 400);
  for (int j = 0; j < m.size(); ++j) {
    if (j == 3) continue;
    // Scenario vectors are the same draws whatever the sample count.
    for (int s = 0; s < m.scenarios(); ++s) {
      ASSERT_FLOAT_EQ(row.scenario_row(j)[s], m.scenario_row(3, j)[s]);
    }
    // The mean over 400 draws is within a few standard errors of the one over 2000.
    EXPECT_NEAR(row.mean_j[j], m.mean(3, j), 4.0 * m.stddev(3, j) / std::sqrt(400.0) + 1e-9);
  }
  // Automatic: the default never goes below the kept scenarios nor above the matrix's samples.
  const LegRow automatic = build_leg_row(n[3].position, n, vessel, windy(), trajectory, options);
  EXPECT_EQ(automatic.samples, 1000);
  options.samples = options.scenarios = 150;
  EXPECT_EQ(build_leg_row(n[3].position, n, vessel, windy(), trajectory, options).samples, 150);
}

TEST(LegRow, PointBetweenTwoNodesCostsBetweenTheirLegs) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, {});
  const auto n = nodes();
  const protocol::LocalPoint mid{(n[1].position.east_m + n[4].position.east_m) / 2,
                                 (n[1].position.north_m + n[4].position.north_m) / 2};
  const LegRow row = build_leg_row(mid, n, vessel, windy(), trajectory, exact_options());
  const ScenarioMatrix m = build_scenario_matrix(n, vessel, windy(), trajectory, exact_options());
  // Half way along the straight 1 -> 4, in paper mode the rest costs about half the leg.
  EXPECT_NEAR(row.mean_j[4], 0.5 * m.mean(1, 4), 0.02 * m.mean(1, 4));
  for (int j = 0; j < m.size(); ++j) EXPECT_GT(row.mean_j[j], 0.0) << j;
  // A zero-length leg to a hold task still costs the station keeping.
  const LegRow at_hold =
      build_leg_row(n[3].position, n, vessel, windy(), trajectory, exact_options());
  ASSERT_GT(n[3].hold_s, 0.0);
  EXPECT_GT(at_hold.mean_j[3], 0.0);
  EXPECT_LT(at_hold.mean_j[3], m.mean(0, 3));
}

TEST(LegRow, InvalidOptionsNameTheField) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, {});
  ScenarioMatrixOptions bad = exact_options();
  bad.scenarios = bad.samples + 1;
  EXPECT_THROW(build_leg_row({0, 0}, nodes(), vessel, windy(), trajectory, bad), Error);
}

}  // namespace
}  // namespace waverley::energy

namespace waverley::energy {
namespace {

TEST(LegRowOptions, IsValidNamesTheBadField) {
  std::string why;
  EXPECT_TRUE(LegRowOptions{}.IsValid(&why)) << why;
  LegRowOptions o;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
  o = {};
  o.samples = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("samples"), std::string::npos) << why;
  o = {};
  o.time_step_s = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("time_step_s"), std::string::npos) << why;
}

}  // namespace
}  // namespace waverley::energy
