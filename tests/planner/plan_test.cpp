// Mission planning end to end on the real energy model and solver: routes within budget, each
// task at most once, risk figures consistent with the chosen risk mode, ordered missions kept in
// order, vehicles starting away from home.
#include "waverley/planner/plan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace waverley::planner {
namespace {

protocol::Mission mission(int tasks, double budget_j, int vehicles = 1) {
  protocol::Mission m;
  m.name = "test";
  m.home_geo = {-41.431043, 147.188485};
  const protocol::LocalFrame frame(m.home_geo);
  for (int k = 0; k < tasks; ++k) {
    protocol::Task t;
    t.id = "t" + std::to_string(k);
    const double a = 2.4 * k, r = 8.0 + 3.0 * k;
    t.position.local = {r * std::cos(a), r * std::sin(a)};
    t.position.geo = frame.to_latlon(t.position.local);
    t.reward = 1 + (k * 7) % 5;
    m.tasks.push_back(t);
  }
  const protocol::Vessel asv =
      protocol::parse_vessel(protocol::default_vessel_resolver(".")("waverley-asv"));
  for (int v = 0; v < vehicles; ++v) {
    protocol::Vehicle vehicle;
    vehicle.id = "asv-" + std::to_string(v + 1);
    vehicle.vessel = asv;
    vehicle.budget_j = budget_j;
    vehicle.start.geo = m.home_geo;
    m.vehicles.push_back(vehicle);
  }
  m.environment.wind_speed_mps = 3.0;
  m.environment.wind_from_deg = 270.0;
  m.environment.gust_mps = 1.0;
  m.planner.samples = 600;
  m.planner.scenarios = 300;
  m.planner.threads = 2;
  m.planner.time_limit_s = 0.5;
  return m;
}

void expect_consistent(const protocol::Mission& m, const Plan& plan) {
  std::set<std::string> seen;
  double reward = 0.0;
  for (const VehiclePlan& v : plan.vehicles) {
    EXPECT_LE(v.energy_mean_j, v.budget_j * (1 + 1e-9)) << v.vehicle;
    double legs = 0.0;
    for (const PlannedLeg& leg : v.legs) legs += leg.mean_j;
    EXPECT_NEAR(legs, v.energy_mean_j, 1e-6 * (1 + legs));
    if (!v.legs.empty()) {
      EXPECT_EQ(v.legs.back().to, "home");
    }
    for (const std::string& task : v.tasks) EXPECT_TRUE(seen.insert(task).second) << task;
    reward += v.reward;
  }
  for (const std::string& task : plan.unassigned) EXPECT_TRUE(seen.insert(task).second) << task;
  EXPECT_EQ(seen.size(), m.tasks.size());
  EXPECT_DOUBLE_EQ(reward, plan.reward);
}

TEST(PlanMission, RoutesFitTheBudgetAndLeaveSomeTasks) {
  const protocol::Mission m = mission(12, 20000.0);
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  EXPECT_EQ(plan.method, "top");
  EXPECT_GT(plan.reward, 0.0);
  EXPECT_LT(plan.reward, plan.reward_available);  // the budget forces a choice
  EXPECT_FALSE(plan.unassigned.empty());
}

TEST(PlanMission, MoreBudgetNeverLessReward) {
  const Plan small = plan_mission(mission(10, 12000.0));
  const Plan large = plan_mission(mission(10, 40000.0));
  EXPECT_GE(large.reward, small.reward);
}

TEST(PlanMission, ScenarioRiskModeKeepsEmpiricalExceedanceBelowAlpha) {
  protocol::Mission m = mission(12, 20000.0);
  m.planner.risk.mode = protocol::RiskMode::kScenarios;
  m.planner.risk.alpha = 0.05;
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  for (const VehiclePlan& v : plan.vehicles) EXPECT_LE(v.p_exceed_scenarios, 0.05);

  protocol::Mission expected = m;
  expected.planner.risk.mode = protocol::RiskMode::kExpected;
  EXPECT_GE(plan_mission(expected).reward, plan.reward);  // a chance constraint only removes
}

TEST(PlanMission, TwoVehiclesShareTheTasks) {
  const protocol::Mission m = mission(14, 15000.0, 2);
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  ASSERT_EQ(plan.vehicles.size(), 2u);
  EXPECT_FALSE(plan.vehicles[0].tasks.empty());
  EXPECT_FALSE(plan.vehicles[1].tasks.empty());
}

TEST(PlanMission, OrderedMissionKeepsTheListedOrder) {
  protocol::Mission m = mission(10, 15000.0);
  m.ordered = true;
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  EXPECT_EQ(plan.method, "ordered");
  int last = -1;
  for (const std::string& task : plan.vehicles[0].tasks) {
    const int index = std::stoi(task.substr(1));
    EXPECT_GT(index, last);
    last = index;
  }
  EXPECT_FALSE(plan.vehicles[0].tasks.empty());
}

TEST(PlanMission, VehicleAwayFromHomeStartsWhereItIs) {
  protocol::Mission m = mission(8, 30000.0);
  m.vehicles[0].start.local = {20.0, -15.0};
  const Plan plan = plan_mission(m);
  ASSERT_FALSE(plan.vehicles[0].legs.empty());
  EXPECT_EQ(plan.vehicles[0].legs.front().from, "start:asv-1");
  EXPECT_EQ(plan.vehicles[0].legs.back().to, "home");
}

TEST(PlanMission, BudgetBelowAnyTaskGivesAnEmptyRoute) {
  const Plan plan = plan_mission(mission(6, 10.0));
  EXPECT_EQ(plan.reward, 0.0);
  EXPECT_EQ(plan.unassigned.size(), 6u);
}

TEST(PlanMission, NoVehiclesIsAnError) {
  protocol::Mission m = mission(3, 1000.0);
  m.vehicles.clear();
  EXPECT_THROW(plan_mission(m), Error);
}

}  // namespace
}  // namespace waverley::planner
