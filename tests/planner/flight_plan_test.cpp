// Flight mode's plans: the numbers of a plan are its routes flown in every scenario, and a route
// whose flights break the budget or the risk bound is repaired until they hold.
#include "planner_test_support.hpp"
#include "waverley/flight_model/route_evaluation.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <vector>

namespace waverley::planner {
namespace {

// The plan's route flown again, independently of the planner, in its scenario worlds.
flight::RouteEvaluation reflown(const protocol::Mission& m, const VehiclePlan& plan) {
  std::vector<flight::RouteStop> stops;
  for (const PlannedTask& t : plan.stops) {
    stops.push_back({{t.position.local.east_m, t.position.local.north_m}, t.hold_s});
  }
  stops.push_back({{plan.home.local.east_m, plan.home.local.north_m}, 0.0});
  const Eigen::Vector2d start(plan.start.local.east_m, plan.start.local.north_m);
  flight::RouteEvaluationOptions o;
  o.scenarios = m.planner.route_scenarios;
  o.seed = m.planner.seed;
  o.threads = 2;
  o.flight.navigation_from_start = true;  // a plan's route starts the mission
  protocol::Vessel vessel = m.vehicles[0].vessel;
  vessel.control.cruise_speed_mps = m.vehicles[0].speed_mps();
  return flight::evaluate_route(vessel, m.environment,
                                flight::at_rest_facing(start, stops.front().position_m), stops, o);
}

TEST(FlightPlan, NumbersAreTheRouteFlownInEveryScenario) {
  protocol::Mission m = test::spiral_mission("flown", 8, 30000.0, 1, 3);
  m.planner.route_scenarios = 24;
  const Plan plan = plan_mission(m);
  ASSERT_EQ(plan.vehicles.size(), 1u);
  const VehiclePlan& v = plan.vehicles[0];
  ASSERT_FALSE(v.tasks.empty());
  EXPECT_EQ(v.evaluation, "route_flights");
  EXPECT_EQ(v.route_scenarios, 24);
  ASSERT_EQ(v.legs.size(), v.tasks.size() + 1);
  ASSERT_EQ(v.route_scenarios_j.size(), 24u);
  for (std::size_t s = 0; s < 24; ++s) {
    double sum = 0.0;
    for (const PlannedLeg& leg : v.legs) sum += leg.scenarios_j.at(s);
    EXPECT_NEAR(v.route_scenarios_j[s], sum, 1e-6 * sum) << "scenario " << s;
  }
  for (const PlannedLeg& leg : v.legs) {
    EXPECT_LE(leg.p05_j, leg.p50_j);
    EXPECT_LE(leg.p50_j, leg.p95_j);
  }
  EXPECT_LE(v.energy_p05_j, v.energy_mean_j);
  EXPECT_GE(v.energy_p95_j, v.energy_mean_j);
  EXPECT_GT(v.duration_mean_s, 0.0);
  // The plan document read back is the plan written (protocol/plan.hpp), quantiles included.
  const nlohmann::json written = to_json(plan);
  EXPECT_EQ(to_json(protocol::parse_plan(written)), written);

  // Flying the plan's route again reproduces its figures (common random numbers).
  const flight::RouteEvaluation again = reflown(m, v);
  for (std::size_t s = 0; s < 24; ++s) {
    EXPECT_NEAR(again.route_j[s], v.route_scenarios_j[s], 1e-9 * v.route_scenarios_j[s]);
  }
}

TEST(FlightPlan, RepairedPlansMeetBudgetAndAlphaWhenFlown) {
  // From tight to loose budgets, under the Gaussian chance constraint: whatever the solver
  // picked on the matrix, the route sent meets P(energy > budget) <= alpha when flown.
  int repairs = 0;
  for (double budget : {9000.0, 12000.0, 15000.0, 18000.0, 21000.0, 24000.0}) {
    SCOPED_TRACE(budget);
    protocol::Mission m = test::spiral_mission("repair", 12, budget);
    m.planner.route_scenarios = 48;
    m.planner.risk.mode = protocol::RiskMode::kGaussian;
    m.planner.risk.alpha = 0.05;
    const Plan plan = plan_mission(m);
    const VehiclePlan& v = plan.vehicles[0];
    repairs += v.repairs;
    if (v.tasks.empty()) continue;
    EXPECT_LE(v.p_exceed_gaussian, 0.05);
    const flight::RouteEvaluation e = reflown(m, v);
    EXPECT_EQ(e.incomplete, 0);
    double mean = 0.0, sq = 0.0;
    for (double x : e.route_j) mean += x / e.scenarios;
    for (double x : e.route_j) sq += (x - mean) * (x - mean) / (e.scenarios - 1);
    const double z = (budget - mean) / std::sqrt(sq);
    EXPECT_GE(z, 1.6448) << "mean " << mean << " J, std " << std::sqrt(sq) << " J";
  }
  // The matrix cannot know each turn, so some of these routes needed the repair.
  EXPECT_GT(repairs, 0);
}

protocol::Mission medium_mission() {
  protocol::MissionParseOptions parse;
  parse.resolve_vessel =
      protocol::default_vessel_resolver(WAVERLEY_SOURCE_DIR "/examples/missions");
  protocol::Mission m = protocol::parse_mission(
      protocol::read_json_file(WAVERLEY_SOURCE_DIR "/examples/missions/waverley-medium.geojson"),
      parse);
  m.planner.samples = 2000;
  m.planner.scenarios = 500;
  m.planner.route_scenarios = 16;
  m.planner.threads = 2;
  return m;
}

TEST(FlightPlan, LeftoverBudgetGoesToTasksOnNoRoute) {
  // The medium example planned without and with the fill (its flights leave room): the fill only
  // adds tasks, and the filled route still fits its budget when flown.
  protocol::Mission m = medium_mission();
  m.planner.route_scenarios = 48;
  m.planner.fill_attempts = 0;
  const Plan kept = plan_mission(m);
  m.planner.fill_attempts = 3;
  const Plan filled = plan_mission(m);
  const VehiclePlan& v = filled.vehicles[0];
  EXPECT_GT(filled.reward, kept.reward);
  for (const std::string& task : kept.vehicles[0].tasks) {
    EXPECT_NE(std::find(v.tasks.begin(), v.tasks.end(), task), v.tasks.end()) << task;
  }
  EXPECT_EQ(v.tasks.size() + filled.unassigned.size(), m.tasks.size());
  const flight::RouteEvaluation e = reflown(m, v);
  EXPECT_EQ(e.incomplete, 0);
  double mean = 0.0;
  for (double x : e.route_j) mean += x / e.scenarios;
  EXPECT_LE(mean, v.budget_j);
}

// Planned on its own calibration, a mission gets the matrix and the plan that measuring gave:
// the basis only saves flying the legs, turns and navigation error again.
TEST(FlightPlan, APlanOnItsOwnCalibrationIsThePlan) {
  protocol::Mission m = test::spiral_mission("basis", 8, 30000.0, 1, 3);
  m.planner.route_scenarios = 8;
  m.planner.threads = 2;
  const PlannedMission measured = plan_mission_with_state(m);
  PlanBasis basis;
  basis.calibrations = {flight_calibration(*measured.state, 0)};
  ASSERT_NE(basis.calibrations[0], nullptr);
  const PlannedMission reused = plan_mission_with_state(m, {}, basis);
  const energy::ScenarioMatrix& a = measured.state->groups[0]->matrix;
  const energy::ScenarioMatrix& b = reused.state->groups[0]->matrix;
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < a.size(); ++j) EXPECT_EQ(a.mean(i, j), b.mean(i, j)) << i << "->" << j;
  }
  EXPECT_EQ(reused.plan.vehicles[0].tasks, measured.plan.vehicles[0].tasks);
  EXPECT_EQ(reused.plan.vehicles[0].energy_mean_j, measured.plan.vehicles[0].energy_mean_j);
  EXPECT_EQ(flight_calibration(*reused.state, 0), basis.calibrations[0]);
  // A calibration of other nodes is refused, not misapplied.
  PlanBasis other;
  other.calibrations = {flight_calibration(*plan_mission_with_state(medium_mission()).state, 0)};
  EXPECT_THROW(plan_mission_with_state(m, {}, other), std::invalid_argument);
}

// The fill adds tasks the matrix prices out but the flights show fit. A plan started from such a
// route keeps it (flown, it still fits) although its solver, on the matrix, cannot.
TEST(FlightPlan, ABasisRouteTheFlightsFitIsKeptWhereTheMatrixRefusesIt) {
  protocol::Mission m = medium_mission();
  const PlannedMission filled = plan_mission_with_state(m);
  m.planner.fill_attempts = 0;
  const Plan kept = plan_mission(m);
  ASSERT_GT(filled.plan.reward, kept.reward);
  PlanBasis basis;
  basis.calibrations = {flight_calibration(*filled.state, 0)};
  basis.initial_routes = {filled.plan.vehicles[0].tasks};
  basis.stagnation_iterations = 200;
  const Plan from_basis = plan_mission_with_state(m, {}, basis).plan;
  EXPECT_GE(from_basis.reward, filled.plan.reward);
  EXPECT_LE(from_basis.vehicles[0].energy_mean_j, from_basis.vehicles[0].budget_j);
}

}  // namespace
}  // namespace waverley::planner
