// Mission planning end to end on the real energy model and solver: routes within budget, each
// task at most once, risk figures consistent with the chosen risk mode, ordered missions kept in
// order, vehicles starting away from home.
#include "waverley/planner/plan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include "planner_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace waverley::planner {
namespace {

protocol::Mission plan_test_mission(int tasks, double budget_j, int vehicles = 1) {
  return test::spiral_mission("test", tasks, budget_j, vehicles);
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
  const protocol::Mission m = plan_test_mission(12, 20000.0);
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  EXPECT_EQ(plan.method, "top");
  EXPECT_GT(plan.reward, 0.0);
  EXPECT_LT(plan.reward, plan.reward_available);  // the budget forces a choice
  EXPECT_FALSE(plan.unassigned.empty());
}

TEST(PlanMission, MoreBudgetNeverLessReward) {
  const Plan small = plan_mission(plan_test_mission(10, 12000.0));
  const Plan large = plan_mission(plan_test_mission(10, 40000.0));
  EXPECT_GE(large.reward, small.reward);
}

TEST(PlanMission, ScenarioRiskModeKeepsEmpiricalExceedanceBelowAlpha) {
  protocol::Mission m = plan_test_mission(12, 20000.0);
  m.planner.risk.mode = protocol::RiskMode::kScenarios;
  m.planner.risk.alpha = 0.05;
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  for (const VehiclePlan& v : plan.vehicles) EXPECT_LE(v.p_exceed_scenarios, 0.05);

  // A chance constraint only removes routes from the solver's choice. (In flight mode the routes
  // are then flown and repaired, a greedy step that need not keep this order: paper mode.)
  protocol::Mission paper = m;
  paper.planner.mode = protocol::TrajectoryMode::kPaper;
  protocol::Mission expected = paper;
  expected.planner.risk.mode = protocol::RiskMode::kExpected;
  EXPECT_GE(plan_mission(expected).reward, plan_mission(paper).reward);
}

TEST(PlanMission, TwoVehiclesShareTheTasks) {
  const protocol::Mission m = plan_test_mission(14, 30000.0, 2);
  const Plan plan = plan_mission(m);
  expect_consistent(m, plan);
  ASSERT_EQ(plan.vehicles.size(), 2u);
  EXPECT_FALSE(plan.vehicles[0].tasks.empty());
  EXPECT_FALSE(plan.vehicles[1].tasks.empty());
  // The plan document read back is the plan written (protocol/plan.hpp).
  const nlohmann::json written = to_json(plan);
  EXPECT_EQ(to_json(protocol::parse_plan(written)), written);
}

TEST(PlanMission, OrderedMissionKeepsTheListedOrder) {
  protocol::Mission m = plan_test_mission(10, 20000.0);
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
  protocol::Mission m = plan_test_mission(8, 30000.0);
  m.vehicles[0].start.local = {20.0, -15.0};
  const Plan plan = plan_mission(m);
  ASSERT_FALSE(plan.vehicles[0].legs.empty());
  EXPECT_EQ(plan.vehicles[0].legs.front().from, "start:asv-1");
  EXPECT_EQ(plan.vehicles[0].legs.back().to, "home");
}

TEST(PlanMission, BudgetBelowAnyTaskGivesAnEmptyRoute) {
  const Plan plan = plan_mission(plan_test_mission(6, 10.0));
  EXPECT_EQ(plan.reward, 0.0);
  EXPECT_EQ(plan.unassigned.size(), 6u);
}

TEST(PlanMission, NoVehiclesIsAnError) {
  protocol::Mission m = plan_test_mission(3, 1000.0);
  m.vehicles.clear();
  EXPECT_THROW(plan_mission(m), Error);
}

}  // namespace
}  // namespace waverley::planner
