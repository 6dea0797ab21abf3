// The supervisor under an operator hold (pause, goto): the plan and task checks (3, 4) pause,
// the voltage and battery checks (1, 2) still fire; return_home() clears the hold.
#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::agent {
namespace {

// supervisor_test_support.hpp's plan and thresholds, with the task check off.
SupervisorOptions options() {
  SupervisorOptions o = test::options();
  o.delta_t = -1.0;
  return o;
}

// E_p = 6000 J: z = 300 / 238.5 = 1.258, S_p = 0.104 < delta_p = 0.85.
SupervisorInput plan_overrun() {
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 6000.0;
  return in;
}

TEST(SupervisorOperatorHold, PlanCheckPausedWhileHeldAndFiresOnceReleased) {
  Supervisor s(test::plan(), options());
  EXPECT_FALSE(s.operator_hold());
  s.set_operator_hold(true);
  EXPECT_TRUE(s.operator_hold());
  for (int i = 0; i < 3; ++i) {
    const SupervisorDecision d = s.tick(plan_overrun());
    EXPECT_EQ(d.recourse, Recourse::kContinue);
    EXPECT_EQ(d.mode, SupervisorMode::kFollowingPlan);
    EXPECT_LT(d.s_p, 0.85);  // still evaluated (for telemetry), just not acted on
  }
  EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);
  s.set_operator_hold(false);
  const SupervisorDecision d = s.tick(plan_overrun());
  EXPECT_EQ(d.recourse, Recourse::kReplan);
  EXPECT_EQ(d.mode, SupervisorMode::kHoldingForReplan);
  EXPECT_EQ(s.mode(), SupervisorMode::kHoldingForReplan);
}

TEST(SupervisorOperatorHold, TaskSkipPausedWhileHeld) {
  SupervisorOptions o = options();
  o.delta_p = -1.0;
  o.delta_t = 0.5;
  // E_t = 1200 J on T1 (N(1000, 100^2)): S_t = 0.0228 < 0.5 and Alg. 1 skips (see
  // supervisor_test.cpp).
  SupervisorInput in = test::healthy();
  in.task_energy_j = 1200.0;
  Supervisor s(test::plan(), o);
  s.set_operator_hold(true);
  const SupervisorDecision held = s.tick(in);
  EXPECT_EQ(held.recourse, Recourse::kContinue);
  EXPECT_FALSE(held.skip.has_value());
  EXPECT_EQ(s.current_index(), 0);
  s.set_operator_hold(false);
  const SupervisorDecision released = s.tick(in);
  EXPECT_EQ(released.recourse, Recourse::kTaskSkip);
  EXPECT_EQ(released.skipped_task, "T1");
  EXPECT_EQ(s.current_index(), 1);
}

TEST(SupervisorOperatorHold, BatteryCheckStillFiresWhileHeld) {
  Supervisor s(test::plan(), options());
  s.set_operator_hold(true);
  SupervisorInput in = plan_overrun();
  in.battery_energy_j = 302400.0;  // S_b = 0.5 < delta_b = 0.6
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.mode, SupervisorMode::kReturningHome);
  EXPECT_NEAR(d.s_b, 0.5, 1e-12);
}

TEST(SupervisorOperatorHold, VoltageCheckStillFiresWhileHeld) {
  Supervisor s(test::plan(), options());
  s.set_operator_hold(true);
  SupervisorInput in = test::healthy();
  in.voltage_v = 10.0;
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kEmergency);
  EXPECT_EQ(s.mode(), SupervisorMode::kEmergency);
}

TEST(SupervisorOperatorHold, ReturnHomeClearsTheHold) {
  Supervisor s(test::plan(), options());
  s.set_operator_hold(true);
  s.return_home();
  EXPECT_FALSE(s.operator_hold());
  EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
  const SupervisorDecision d = s.tick(plan_overrun());
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_EQ(d.mode, SupervisorMode::kReturningHome);
}

}  // namespace
}  // namespace waverley::agent
