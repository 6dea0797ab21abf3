// The low-voltage failsafe (ArduPilot's BATT_LOW_VOLT / BATT_LOW_TIMER): V_m below V_low for the
// timer -> return home, after V_lim and before S_b; a recovery restarts the timer; never paused
// while holding for a replan; disabled by default.
#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace waverley::agent {
namespace {

// supervisor_test_support.hpp's plan and thresholds (V_lim 10.2 V) with V_low = 11 V, 10 s.
SupervisorOptions low_voltage_options() {
  SupervisorOptions o = test::options();
  o.low_voltage_v = 11.0;
  o.low_voltage_timer_s = 10.0;
  return o;
}

// Healthy but for V_m = 10.8 V: below V_low, above V_lim.
SupervisorInput below_low(double t_s) {
  SupervisorInput in = test::healthy();
  in.time_s = t_s;
  in.voltage_v = 10.8;
  return in;
}

SupervisorInput healthy_at(double t_s) {
  SupervisorInput in = test::healthy();
  in.time_s = t_s;
  return in;
}

TEST(SupervisorLowVoltage, DisabledByDefault) {
  const SupervisorOptions defaults;
  EXPECT_EQ(defaults.low_voltage_v, 0.0);
  EXPECT_EQ(defaults.low_voltage_timer_s, 10.0);
  Supervisor s(test::plan(), test::options());
  for (int i = 0; i <= 200; ++i) {
    const SupervisorDecision d = s.tick(below_low(0.5 * i));  // 100 s at 10.8 V
    ASSERT_EQ(d.recourse, Recourse::kContinue) << "t = " << 0.5 * i;
    EXPECT_TRUE(std::isnan(d.low_voltage_s));
  }
  EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);
}

TEST(SupervisorLowVoltage, ReturnsHomeOnlyAfterTheTimer) {
  Supervisor s(test::plan(), low_voltage_options());
  EXPECT_EQ(s.tick(healthy_at(99.5)).recourse, Recourse::kContinue);
  // Below from t = 100 s: nothing until 110 s.
  for (int i = 0; i < 20; ++i) {
    const double t = 100.0 + 0.5 * i;
    const SupervisorDecision d = s.tick(below_low(t));
    ASSERT_EQ(d.recourse, Recourse::kContinue) << "t = " << t;
    EXPECT_DOUBLE_EQ(d.low_voltage_s, t - 100.0);
    EXPECT_EQ(d.return_reason, ReturnReason::kNone);
  }
  const SupervisorDecision d = s.tick(below_low(110.0));
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.return_reason, ReturnReason::kLowVoltage);
  EXPECT_EQ(d.mode, SupervisorMode::kReturningHome);
  EXPECT_DOUBLE_EQ(d.low_voltage_s, 10.0);
  EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
  // Once going home it is moot: it does not fire again.
  EXPECT_EQ(s.tick(below_low(111.0)).recourse, Recourse::kContinue);
  EXPECT_STREQ(to_string(ReturnReason::kLowVoltage), "low_voltage");
  EXPECT_STREQ(to_string(ReturnReason::kBattery), "battery");
}

TEST(SupervisorLowVoltage, ARecoveryRestartsTheTimer) {
  Supervisor s(test::plan(), low_voltage_options());
  for (int i = 0; i < 19; ++i) ASSERT_EQ(s.tick(below_low(0.5 * i)).recourse, Recourse::kContinue);
  // 9.5 s: back up to the level exactly (not below) -> the timer stops.
  SupervisorInput at_level = healthy_at(9.5);
  at_level.voltage_v = 11.0;
  const SupervisorDecision recovered = s.tick(at_level);
  EXPECT_EQ(recovered.recourse, Recourse::kContinue);
  EXPECT_TRUE(std::isnan(recovered.low_voltage_s));
  // Below again from 10 s: 20 s is the first tick 10 s below, not 10 s (after the first drop).
  for (int i = 0; i < 20; ++i) {
    const double t = 10.0 + 0.5 * i;
    const SupervisorDecision d = s.tick(below_low(t));
    ASSERT_EQ(d.recourse, Recourse::kContinue) << "t = " << t;
    EXPECT_DOUBLE_EQ(d.low_voltage_s, t - 10.0);
  }
  const SupervisorDecision d = s.tick(below_low(20.0));
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.return_reason, ReturnReason::kLowVoltage);
}

TEST(SupervisorLowVoltage, OrderLimitVoltageFirstThenLowVoltageThenBattery) {
  SupervisorOptions o = low_voltage_options();
  o.low_voltage_timer_s = 0.0;  // acts on the first tick below
  {
    // Below both levels: V_lim wins.
    Supervisor s(test::plan(), o);
    SupervisorInput in = below_low(0.0);
    in.voltage_v = 10.0;
    const SupervisorDecision d = s.tick(in);
    EXPECT_EQ(d.recourse, Recourse::kEmergency);
    EXPECT_EQ(s.mode(), SupervisorMode::kEmergency);
  }
  {
    // Timer run out while above V_lim, then below V_lim: emergency, not home.
    Supervisor s(test::plan(), low_voltage_options());
    for (int i = 0; i < 19; ++i)
      ASSERT_EQ(s.tick(below_low(0.5 * i)).recourse, Recourse::kContinue);
    SupervisorInput in = below_low(10.0);
    in.voltage_v = 10.1;
    EXPECT_EQ(s.tick(in).recourse, Recourse::kEmergency);
  }
  // S_b = 0.5 < delta_b = 0.6 at E_b = 302,400 J as well as V_m below V_low.
  SupervisorInput both = below_low(0.0);
  both.battery_energy_j = 302400.0;
  {
    Supervisor s(test::plan(), o);
    const SupervisorDecision d = s.tick(both);
    EXPECT_EQ(d.recourse, Recourse::kReturnHome);
    EXPECT_EQ(d.return_reason, ReturnReason::kLowVoltage);
    EXPECT_TRUE(std::isnan(d.s_b));  // decided before the survivals
  }
  {
    // With the timer still running the battery check returns home, and says so.
    Supervisor s(test::plan(), low_voltage_options());
    const SupervisorDecision d = s.tick(both);
    EXPECT_EQ(d.recourse, Recourse::kReturnHome);
    EXPECT_EQ(d.return_reason, ReturnReason::kBattery);
    EXPECT_NEAR(d.s_b, 0.5, 1e-12);
  }
}

TEST(SupervisorLowVoltage, NotPausedWhileHoldingForAReplan) {
  Supervisor s(test::plan(), low_voltage_options());
  SupervisorInput overrun = below_low(0.0);
  overrun.plan_energy_j = 6000.0;  // S_p = 0.104 < 0.85
  ASSERT_EQ(s.tick(overrun).recourse, Recourse::kReplan);
  ASSERT_EQ(s.mode(), SupervisorMode::kHoldingForReplan);
  for (int i = 1; i < 20; ++i) {
    const SupervisorDecision d = s.tick(below_low(0.5 * i));
    ASSERT_EQ(d.recourse, Recourse::kContinue);
    EXPECT_EQ(d.mode, SupervisorMode::kHoldingForReplan);
    EXPECT_DOUBLE_EQ(d.low_voltage_s, 0.5 * i);  // the timer runs from the replan tick
  }
  const SupervisorDecision d = s.tick(below_low(10.0));
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.return_reason, ReturnReason::kLowVoltage);
  EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
}

TEST(SupervisorLowVoltage, TimerKeepsRunningAcrossANewPlan) {
  Supervisor s(test::plan(), low_voltage_options());
  for (int i = 0; i < 19; ++i) ASSERT_EQ(s.tick(below_low(0.5 * i)).recourse, Recourse::kContinue);
  s.replan_received(test::plan());  // the battery does not care about the plan
  EXPECT_EQ(s.tick(below_low(10.0)).return_reason, ReturnReason::kLowVoltage);
}

TEST(SupervisorLowVoltage, InvalidOptionsAreRejectedNamingTheField) {
  std::string why;
  SupervisorOptions o = low_voltage_options();
  ASSERT_TRUE(o.IsValid(&why)) << why;
  o.low_voltage_v = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_v"), std::string::npos) << why;
  EXPECT_THROW(Supervisor(test::plan(), o), std::invalid_argument);

  o = low_voltage_options();
  o.low_voltage_timer_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_timer_s"), std::string::npos) << why;
  EXPECT_THROW(Supervisor(test::plan(), o), std::invalid_argument);
  o.low_voltage_timer_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_timer_s"), std::string::npos) << why;

  // At or below V_lim the low level could never act first.
  o = low_voltage_options();
  o.low_voltage_v = 10.2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_v must be > limit_voltage_v"), std::string::npos) << why;
  o.limit_voltage_v = 0.0;  // ... unless V_lim is disabled
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.low_voltage_v = -1.0;  // disabled: anything finite
  o.limit_voltage_v = 10.2;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace
}  // namespace waverley::agent
