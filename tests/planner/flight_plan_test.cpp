// Flight mode's plans: the numbers of a plan are its routes flown in every scenario, and a route
// whose flights break the budget or the risk bound is repaired until they hold.
#include "planner_test_support.hpp"
#include "waverley/energy_model/battery_model.hpp"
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

// Near the battery the route must keep P(run out) <= alpha against the battery's usable energy
// (its cut-off at the hotel load), not only the budget; the plan ships its worlds whole.
TEST(FlightPlan, NearTheBatteryTheRouteKeepsTheRunOutBoundAndShipsItsWorlds) {
  protocol::Mission m = test::spiral_mission("battery", 10, 30000.0, 1, 3);
  m.planner.route_scenarios = 48;
  m.planner.threads = 2;
  // A battery with 1.02 x the budget in it: the budget alone would let the route run it flat.
  m.vehicles[0].state_of_charge = 1.02 * 30000.0 / m.vehicles[0].vessel.battery.capacity_j;
  const Plan bounded = plan_mission(m);
  m.planner.risk.run_out_alpha = -1.0;
  const Plan unbounded = plan_mission(m);
  const VehiclePlan& v = bounded.vehicles[0];
  ASSERT_TRUE(std::isfinite(v.p_run_out));
  EXPECT_LE(v.p_run_out, 0.001);
  EXPECT_LE(bounded.reward, unbounded.reward);
  EXPECT_GT(unbounded.vehicles[0].p_run_out, 0.001);  // the bound changed the route
  // The usable energy is below the charge's: the bottom of the battery cannot be spent.
  const energy::BatteryModel battery = energy::battery_model(m.vehicles[0].vessel.battery);
  EXPECT_LT(v.supervisor.usable_j, v.supervisor.state_of_charge * battery.capacity_j);
  EXPECT_NEAR(
      v.supervisor.usable_j,
      battery.usable_energy_j(v.supervisor.state_of_charge, m.vehicles[0].vessel.hotel.mean_w),
      1e-6 * v.supervisor.usable_j);
  // The worlds: one per completed flight, each leg's energy the flight's, home from the last
  // task the leg home itself.
  const protocol::RouteWorlds& w = v.worlds;
  ASSERT_EQ(w.leg_j.size(), v.legs.size());
  ASSERT_EQ(w.size(), 48u);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto s = static_cast<std::size_t>(w.index[i]);
    for (std::size_t k = 0; k < v.legs.size(); ++k) {
      EXPECT_DOUBLE_EQ(w.leg_j[k][i], v.legs[k].scenarios_j[s]);
      EXPECT_GT(w.leg_s[k][i], 0.0);
    }
    EXPECT_DOUBLE_EQ(w.home_j.back()[i], w.leg_j.back()[i]);
    EXPECT_DOUBLE_EQ(w.home_j.front()[i], 0.0);  // the route starts at home
    // Going home from a task costs less than the rest of the route from it (it skips tasks).
    for (std::size_t k = 1; k + 1 < v.legs.size(); ++k) {
      double rest = 0.0;
      for (std::size_t l = k; l < v.legs.size(); ++l) rest += w.leg_j[l][i];
      EXPECT_LT(w.home_j[k][i], rest) << "leg " << k << ", world " << s;
    }
  }
  // Written and read back, the worlds are the document's (rounded to 0.1 J).
  const protocol::VehiclePlan back = protocol::parse_vehicle_plan(protocol::to_json(v));
  ASSERT_EQ(back.worlds.size(), w.size());
  EXPECT_NEAR(back.worlds.leg_j[1][7], w.leg_j[1][7], 0.05);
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
  m.planner.time_limit_s = 60.0;  // stagnation ends the search, the same on a busy machine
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
