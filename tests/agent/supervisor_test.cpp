#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace waverley::agent {
namespace {

// Every check fires at once:
//   V = 10.0 < 10.2;
//   E_b = 302,400 -> S_b = 0.5 < 0.6;
//   E_p = 6000 -> z = 300 / 238.5 = 1.258, S_p = 0.104 < 0.85;
//   E_t = 1200 on T1 -> z = 2, S_t = 0.0228 < 0.5, and Alg. 1 skips: E'_t = 30/60 * 1200 = 600,
//   cheapest remaining T3 (1500 J, reward 3): e = 0 < 600, s = 3 > s_t = 1 -> skip.
SupervisorInput everything_wrong() {
  SupervisorInput in = test::healthy();
  in.voltage_v = 10.0;
  in.battery_energy_j = 302400.0;
  in.plan_energy_j = 6000.0;
  in.task_energy_j = 1200.0;
  return in;
}

TEST(Supervisor, ContinuesWhenHealthyAndReportsSurvivals) {
  Supervisor s(test::plan(), test::options());
  const SupervisorDecision d = s.tick(test::healthy());
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_EQ(d.mode, SupervisorMode::kFollowingPlan);
  EXPECT_NEAR(d.s_b, 1.0, 1e-12);
  EXPECT_NEAR(d.s_p, 1.0, 1e-12);
  EXPECT_NEAR(d.s_t, 1.0 - 2.866515718791939e-07, 1e-12);  // z = -5
  EXPECT_FALSE(d.skip.has_value());
  EXPECT_NEAR(s.plan_survival(5700.0), 0.5, 1e-12);
  EXPECT_NEAR(s.plan_survival(6000.0), 0.5 * std::erfc(300.0 / std::sqrt(56900.0) / std::sqrt(2.0)),
              1e-12);
}

// The subsumption order: each check fires only when every higher one is disabled.
TEST(Supervisor, RecoursePriorityOrderAndDisabledThresholds) {
  SupervisorOptions o = test::options();
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(everything_wrong());
    EXPECT_EQ(d.recourse, Recourse::kEmergency);
    EXPECT_EQ(s.mode(), SupervisorMode::kEmergency);
  }
  o.limit_voltage_v = -1.0;
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(everything_wrong());
    EXPECT_EQ(d.recourse, Recourse::kReturnHome);
    EXPECT_NEAR(d.s_b, 0.5, 1e-12);
    EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
  }
  o.delta_b = -1.0;
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(everything_wrong());
    EXPECT_EQ(d.recourse, Recourse::kReplan);
    EXPECT_NEAR(d.s_p, 0.1042, 1e-3);
    EXPECT_EQ(s.mode(), SupervisorMode::kHoldingForReplan);
  }
  o.delta_p = -1.0;
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(everything_wrong());
    EXPECT_EQ(d.recourse, Recourse::kTaskSkip);
    EXPECT_NEAR(d.s_t, 0.02275, 1e-4);
    ASSERT_TRUE(d.skip.has_value());
    EXPECT_DOUBLE_EQ(d.skip->energy_budget_j, 600.0);
    EXPECT_EQ(d.skipped_task, "T1");
    EXPECT_EQ(s.record().skipped, (std::vector<std::string>{"T1"}));
    EXPECT_EQ(s.current_task()->id, "T2");
    EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);
  }
  o.delta_t = -1.0;
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(everything_wrong());
    EXPECT_EQ(d.recourse, Recourse::kContinue);
    EXPECT_FALSE(d.skip.has_value());
    EXPECT_EQ(s.current_task()->id, "T1");
  }
}

// When S_t is low but Alg. 1 keeps the task, the supervisor continues (and keeps asking).
TEST(Supervisor, TaskCheckThatKeepsTheTaskContinues) {
  SupervisorOptions o = test::options();
  o.delta_p = -1.0;
  Supervisor s(test::plan(), o);
  SupervisorInput in = test::healthy();
  in.task_energy_j = 1200.0;      // S_t = 0.0228 < 0.5
  in.distance_remaining_m = 1.0;  // E'_t = 1/60 * 1200 = 20 J: T3 (1500 J) is taken, s = 3 > 1
  EXPECT_EQ(s.tick(in).recourse, Recourse::kTaskSkip);  // ... still skips: the loop starts
  Supervisor keep(test::plan(), o);
  in.distance_remaining_m = 0.0;  // E'_t = 0: nothing affordable -> keep
  const SupervisorDecision d = keep.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  ASSERT_TRUE(d.skip.has_value());
  EXPECT_FALSE(d.skip->skip);
  EXPECT_EQ(keep.current_task()->id, "T1");
}

TEST(Supervisor, ChecksPauseWhileHoldingForAReplanButVoltageDoesNot) {
  Supervisor s(test::plan(), test::options());
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 6000.0;
  ASSERT_EQ(s.tick(in).recourse, Recourse::kReplan);
  in = everything_wrong();
  in.voltage_v = 12.0;
  const SupervisorDecision held = s.tick(in);
  EXPECT_EQ(held.recourse, Recourse::kContinue);
  EXPECT_EQ(held.mode, SupervisorMode::kHoldingForReplan);
  EXPECT_TRUE(std::isnan(held.s_b));
  EXPECT_TRUE(std::isnan(held.s_p));
  EXPECT_TRUE(std::isnan(held.s_t));
  in.voltage_v = 10.1;
  EXPECT_EQ(s.tick(in).recourse, Recourse::kEmergency);
  // Emergency is latched: the voltage recovering (motors off) does not lift it.
  in = test::healthy();
  const SupervisorDecision after = s.tick(in);
  EXPECT_EQ(after.recourse, Recourse::kContinue);
  EXPECT_EQ(after.mode, SupervisorMode::kEmergency);
  s.replan_received(test::plan());
  EXPECT_EQ(s.mode(), SupervisorMode::kEmergency);
}

TEST(Supervisor, ReplanReceivedResumesAndReplanFailedGoesHome) {
  Supervisor s(test::plan(), test::options());
  s.leg_completed(950.0);
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 6000.0;
  ASSERT_EQ(s.tick(in).recourse, Recourse::kReplan);
  EXPECT_EQ(s.record().completed, (std::vector<std::string>{"T1"}));
  EXPECT_EQ(s.record().completed_energy_j, (std::vector<double>{950.0}));

  SupervisorPlan next;
  next.tasks = {{"T3", 3.0, {1400.0, 110.0, {}}}};
  next.home_leg = {900.0, 80.0, {}};
  next.battery = {302400.0, 275.0};
  s.replan_received(next);
  EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);
  EXPECT_EQ(s.current_task()->id, "T3");
  EXPECT_EQ(s.tick(test::healthy()).recourse, Recourse::kContinue);
  EXPECT_EQ(s.record().completed.size(), 1u);  // the record is cumulative over plans

  in = test::healthy();
  in.plan_energy_j = 3000.0;  // H_p = N(2300, 136^2): S_p ~ 0
  ASSERT_EQ(s.tick(in).recourse, Recourse::kReplan);
  s.replan_failed();
  EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
  EXPECT_EQ(s.tick(everything_wrong()).recourse, Recourse::kEmergency);  // voltage still counts
}

TEST(Supervisor, HomeLegHasNothingToReplanOrSkip) {
  Supervisor s(test::plan(), test::options());
  s.leg_completed(1000.0);
  s.leg_completed(2000.0);
  s.leg_completed(1500.0);
  ASSERT_TRUE(s.on_home_leg());
  EXPECT_EQ(s.current_task(), nullptr);
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 6000.0;  // S_p low
  in.task_energy_j = 5000.0;  // S_t of the home leg ~ 0
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_LT(d.s_p, 0.85);
  EXPECT_LT(d.s_t, 1e-6);
  s.leg_completed(1200.0);
  EXPECT_EQ(s.mode(), SupervisorMode::kDone);
  EXPECT_EQ(s.record().completed, (std::vector<std::string>{"T1", "T2", "T3"}));
  EXPECT_EQ(s.tick(everything_wrong()).recourse, Recourse::kEmergency);
}

// Scenario survivals: per-scenario sums of the legs (common random numbers), not the Gaussian.
//   T1 {900, 1000, 1100, 1400}, T2 {1800, 2000, 2100, 2500}, T3 {1400, 1500, 1550, 1800},
//   home {1100, 1200, 1250, 1500} -> sums {5200, 5700, 6000, 7200}.
//   S_p(5900) = 2/4 (6000 and 7200 exceed it); S_t(1050) on T1 = 2/4 (1100, 1400).
TEST(Supervisor, ScenarioSurvivalsWhenEveryLegCarriesSamples) {
  SupervisorPlan p = test::plan();
  p.tasks[0].leg.scenarios_j = {900.0f, 1000.0f, 1100.0f, 1400.0f};
  p.tasks[1].leg.scenarios_j = {1800.0f, 2000.0f, 2100.0f, 2500.0f};
  p.tasks[2].leg.scenarios_j = {1400.0f, 1500.0f, 1550.0f, 1800.0f};
  p.home_leg.scenarios_j = {1100.0f, 1200.0f, 1250.0f, 1500.0f};
  Supervisor s(p, test::options());
  EXPECT_DOUBLE_EQ(s.plan_survival(5900.0), 0.5);
  EXPECT_DOUBLE_EQ(s.plan_survival(7199.0), 0.25);
  EXPECT_DOUBLE_EQ(s.task_survival(1050.0), 0.5);
  s.leg_completed(1000.0);
  EXPECT_DOUBLE_EQ(s.task_survival(2050.0), 0.5);  // now T2's samples

  SupervisorOptions gaussian = test::options();
  gaussian.use_scenarios = false;
  Supervisor g(p, gaussian);
  EXPECT_NEAR(g.plan_survival(5900.0), 0.5 * std::erfc(200.0 / std::sqrt(56900.0 * 2.0)), 1e-12);

  p.tasks[1].leg.scenarios_j.pop_back();  // lengths differ: fall back to the Gaussians
  Supervisor mixed(p, test::options());
  EXPECT_NEAR(mixed.plan_survival(5900.0), g.plan_survival(5900.0), 1e-12);
}

TEST(Supervisor, RejectsInvalidPlansAndOptions) {
  SupervisorPlan p = test::plan();
  p.battery.mean = 0.0;
  EXPECT_THROW(Supervisor(p, test::options()), std::invalid_argument);
  p = test::plan();
  p.tasks[1].leg.std_j = -1.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("tasks[1]"), std::string::npos);
  SupervisorOptions o = test::options();
  o.delta_p = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(Supervisor(test::plan(), o), std::invalid_argument);
  EXPECT_STREQ(to_string(Recourse::kTaskSkip), "task_skip");
  EXPECT_STREQ(to_string(SupervisorMode::kHoldingForReplan), "holding_for_replan");
}

}  // namespace
}  // namespace waverley::agent
