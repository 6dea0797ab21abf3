// The Monte Carlo scenario matrix: structure, physics trends (the paper's Fig. 22), asymmetry under
// wind, common random numbers and determinism across thread counts.
#include "waverley/energy_model/scenario_matrix.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>

namespace waverley::energy {
namespace {

protocol::Environment calm() {
  protocol::Environment env;
  env.wind_speed_sigma = env.current_speed_sigma = 0.0;
  env.wind_direction_sigma_deg = env.current_direction_sigma_deg = 0.0;
  return env;
}

protocol::Environment westerly(double speed) {
  protocol::Environment env = calm();
  env.wind_speed_mps = speed;
  env.wind_from_deg = 270.0;  // blows towards the east
  env.gust_mps = 1.0;
  return env;
}

TrajectoryOptions paper(const protocol::Vessel& vessel) {
  return TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, {});
}

ScenarioMatrixOptions small(int threads = 1) {
  ScenarioMatrixOptions o;
  o.samples = 400;
  o.scenarios = 200;
  o.seed = 7;
  o.threads = threads;
  return o;
}

// Home and tasks on rays of different lengths and headings.
std::vector<MatrixNode> star() {
  std::vector<MatrixNode> nodes{{"home", {0, 0}, 0}};
  const double lengths[] = {5, 12, 20, 31, 44, 58};
  for (int k = 0; k < 6; ++k) {
    const double a = 0.9 * k + 0.3;
    nodes.push_back(
        {"t" + std::to_string(k), {lengths[k] * std::cos(a), lengths[k] * std::sin(a)}, 0});
  }
  return nodes;
}

double r_squared_through_origin(const std::vector<double>& x, const std::vector<double>& y) {
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += x[i] * y[i], sxx += x[i] * x[i];
  const double slope = sxy / sxx;
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / y.size();
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ss_res += std::pow(y[i] - slope * x[i], 2);
    ss_tot += std::pow(y[i] - mean, 2);
  }
  return 1.0 - ss_res / ss_tot;
}

TEST(ScenarioMatrix, DiagonalIsZeroAndStorageIsCompact) {
  const auto vessel = test::load_preset("waverley-asv");
  const auto nodes = star();
  const ScenarioMatrix m =
      build_scenario_matrix(nodes, vessel, westerly(3), paper(vessel), small());
  ASSERT_EQ(m.size(), 7);
  for (int i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m.mean(i, i), 0.0);
    EXPECT_EQ(m.stddev(i, i), 0.0);
    for (int j = 0; j < m.size(); ++j) {
      if (i != j) {
        EXPECT_GT(m.mean(i, j), 0.0) << i << "->" << j;
      }
    }
  }
  EXPECT_EQ(m.scenario_bytes(), 7u * 7u * 200u * sizeof(float));
  EXPECT_EQ(m.normality().legs_tested, 42);
}

TEST(ScenarioMatrix, PaperModeIsSymmetricWithoutWind) {
  const auto vessel = test::load_preset("waverley-asv");
  const ScenarioMatrix m = build_scenario_matrix(star(), vessel, calm(), paper(vessel), small());
  for (int i = 0; i < m.size(); ++i) {
    for (int j = i + 1; j < m.size(); ++j) {
      EXPECT_NEAR(m.mean(i, j), m.mean(j, i), 1e-9 * m.mean(i, j));
      EXPECT_NEAR(m.stddev(i, j), m.stddev(j, i), 1e-6 * m.stddev(i, j));
    }
  }
}

// The paper's Fig. 22: mean leg energy grows in proportion to length and its spread linearly
// with the leg's duration.
TEST(ScenarioMatrix, PaperModeMeanProportionalToLengthStdLinearInDuration) {
  const auto vessel = test::load_preset("waverley-asv");
  const auto nodes = star();
  const TrajectoryOptions options = paper(vessel);
  const ScenarioMatrix m = build_scenario_matrix(nodes, vessel, calm(), options, small());
  std::vector<double> length, duration, mean, sd;
  for (int i = 0; i < m.size(); ++i) {
    for (int j = 0; j < m.size(); ++j) {
      if (i == j) continue;
      const double d = protocol::distance_m(nodes[i].position, nodes[j].position);
      length.push_back(d);
      duration.push_back(d / options.speed_mps);
      mean.push_back(m.mean(i, j));
      sd.push_back(m.stddev(i, j));
    }
  }
  EXPECT_GT(r_squared_through_origin(length, mean), 0.99);
  EXPECT_GT(r_squared_through_origin(duration, sd), 0.99);
}

TEST(ScenarioMatrix, HeadwindLegsCostMoreThanDownwindLegs) {
  const auto vessel = test::load_preset("waverley-asv");
  std::vector<MatrixNode> nodes{{"home", {0, 0}, 0}, {"east", {40, 0}, 0}};
  const ScenarioMatrix m =
      build_scenario_matrix(nodes, vessel, westerly(6), paper(vessel), small());
  // The wind blows from the west: home -> east runs downwind, east -> home into the wind.
  EXPECT_GT(m.mean(1, 0), 1.05 * m.mean(0, 1));
}

TEST(ScenarioMatrix, IdenticalForOneAndTwoThreads) {
  const auto vessel = test::load_preset("waverley-asv");
  protocol::Environment env = westerly(3);
  env.wind_speed_sigma = 0.2;
  env.wind_direction_sigma_deg = 15;
  const ScenarioMatrix a = build_scenario_matrix(star(), vessel, env, paper(vessel), small(1));
  const ScenarioMatrix b = build_scenario_matrix(star(), vessel, env, paper(vessel), small(2));
  EXPECT_EQ(b.timings().threads, 2);
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a.mean(i, j), b.mean(i, j));
      EXPECT_EQ(a.stddev(i, j), b.stddev(i, j));
      for (int s = 0; s < a.scenarios(); ++s) {
        ASSERT_EQ(a.scenario_row(i, j)[s], b.scenario_row(i, j)[s]);
      }
    }
  }
}

TEST(ScenarioMatrix, AnotherSeedGivesOtherScenarios) {
  const auto vessel = test::load_preset("waverley-asv");
  ScenarioMatrixOptions other = small();
  other.seed = 8;
  const ScenarioMatrix a = build_scenario_matrix(star(), vessel, calm(), paper(vessel), small());
  const ScenarioMatrix b = build_scenario_matrix(star(), vessel, calm(), paper(vessel), other);
  EXPECT_NE(a.scenario_row(0, 1)[0], b.scenario_row(0, 1)[0]);
  EXPECT_NEAR(a.mean(0, 1), b.mean(0, 1), 0.05 * a.mean(0, 1));  // same distribution
}

// Common random numbers: scenario s is one vessel and one weather on every leg, so two legs'
// scenario energies are strongly correlated (independent draws would give ~0).
TEST(ScenarioMatrix, ScenariosShareOneDrawAcrossLegs) {
  const auto vessel = test::load_preset("waverley-asv");
  const ScenarioMatrix m = build_scenario_matrix(star(), vessel, calm(), paper(vessel), small());
  const float* x = m.scenario_row(0, 2);
  const float* y = m.scenario_row(3, 5);
  const int n = m.scenarios();
  double mx = 0, my = 0;
  for (int s = 0; s < n; ++s) mx += x[s], my += y[s];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (int s = 0; s < n; ++s) {
    sxy += (x[s] - mx) * (y[s] - my);
    sxx += (x[s] - mx) * (x[s] - mx);
    syy += (y[s] - my) * (y[s] - my);
  }
  EXPECT_GT(sxy / std::sqrt(sxx * syy), 0.9);
}

TEST(ScenarioMatrix, HoldTaskAddsStationKeepingEnergy) {
  const auto vessel = test::load_preset("waverley-asv");
  std::vector<MatrixNode> nodes{{"home", {0, 0}, 0}, {"pass", {30, 10}, 0}, {"hold", {30, 10}, 60}};
  const ScenarioMatrix m =
      build_scenario_matrix(nodes, vessel, westerly(3), paper(vessel), small());
  // At least the hotel load for the hold's duration on top of the same leg without it.
  EXPECT_GT(m.mean(0, 2) - m.mean(0, 1), 60.0 * vessel.hotel.mean_w * 0.9);
  // A zero-length leg into a hold still costs the hold.
  EXPECT_GT(m.mean(1, 2), 60.0 * vessel.hotel.mean_w * 0.9);
  EXPECT_EQ(m.mean(2, 1), 0.0);  // zero length and no hold at the end
}

TEST(ScenarioMatrix, RealisticModeCostsMoreThanPaperMode) {
  const auto vessel = test::load_preset("waverley-asv");
  TrajectoryOptions realistic = paper(vessel);
  realistic.mode = protocol::TrajectoryMode::kRealistic;
  const ScenarioMatrix p = build_scenario_matrix(star(), vessel, calm(), paper(vessel), small());
  const ScenarioMatrix r = build_scenario_matrix(star(), vessel, calm(), realistic, small());
  for (int j = 1; j < p.size(); ++j) EXPECT_GT(r.mean(0, j), p.mean(0, j)) << j;
}

TEST(ScenarioMatrix, RejectsBadOptions) {
  const auto vessel = test::load_preset("waverley-asv");
  ScenarioMatrixOptions o = small();
  o.scenarios = o.samples + 1;
  EXPECT_THROW(build_scenario_matrix(star(), vessel, calm(), paper(vessel), o), Error);
  o = small();
  o.samples = 0;
  EXPECT_THROW(build_scenario_matrix(star(), vessel, calm(), paper(vessel), o), Error);
  EXPECT_THROW(build_scenario_matrix({}, vessel, calm(), paper(vessel), small()), Error);
}

TEST(ScenarioMatrix, ReportsProgressUpToTheLegCount) {
  const auto vessel = test::load_preset("waverley-asv");
  std::size_t last_done = 0, last_total = 0;
  build_scenario_matrix(star(), vessel, calm(), paper(vessel), small(2),
                        [&](std::size_t done, std::size_t total) {
                          EXPECT_GE(done, last_done);
                          last_done = done;
                          last_total = total;
                        });
  EXPECT_EQ(last_total, 42u);
  EXPECT_EQ(last_done, 42u);
}

}  // namespace
}  // namespace waverley::energy

namespace waverley::energy {
namespace {

// The heading tables are an approximation: bound its error against the exact evaluation, in wind
// with gusts and a current, for both trajectory modes.
TEST(ScenarioMatrix, HeadingTablesAgreeWithExactEvaluation) {
  const auto vessel = test::load_preset("waverley-asv");
  protocol::Environment env = westerly(5);
  env.current_speed_mps = 0.1;
  env.current_to_deg = 30;
  env.wind_speed_sigma = 0.2;
  env.wind_direction_sigma_deg = 20;
  for (auto mode : {protocol::TrajectoryMode::kPaper, protocol::TrajectoryMode::kRealistic}) {
    TrajectoryOptions options = paper(vessel);
    options.mode = mode;
    ScenarioMatrixOptions exact = small(2);
    exact.samples = exact.scenarios = 100;
    exact.tabulate_headings = false;
    ScenarioMatrixOptions tabulated = exact;
    tabulated.tabulate_headings = true;
    // Enough legs that states recur more often than the grid has headings.
    std::vector<MatrixNode> nodes = star();
    for (int k = 0; k < 6; ++k) {
      nodes.push_back({"u" + std::to_string(k), {-30.0 + 9 * k, 25.0 - 7 * k}, 0});
    }
    const ScenarioMatrix a = build_scenario_matrix(nodes, vessel, env, options, exact);
    const ScenarioMatrix b = build_scenario_matrix(nodes, vessel, env, options, tabulated);
    double worst_mean = 0.0, worst_scenario = 0.0;
    for (int i = 0; i < a.size(); ++i) {
      for (int j = 0; j < a.size(); ++j) {
        if (i == j) continue;
        worst_mean = std::max(worst_mean, std::abs(a.mean(i, j) - b.mean(i, j)) / a.mean(i, j));
        for (int s = 0; s < a.scenarios(); ++s) {
          const double x = a.scenario_row(i, j)[s], y = b.scenario_row(i, j)[s];
          worst_scenario = std::max(worst_scenario, std::abs(x - y) / x);
        }
      }
    }
    EXPECT_LT(worst_mean, 1e-3) << protocol::to_string(mode);
    EXPECT_LT(worst_scenario, 1e-2) << protocol::to_string(mode);
    std::printf("%s: worst relative difference mean %.2e, scenario %.2e\n",
                std::string(protocol::to_string(mode)).c_str(), worst_mean, worst_scenario);
  }
}

}  // namespace
}  // namespace waverley::energy
