// The supervisor's forecast checks: each survival also evaluated at the energy the forecast
// expects H ahead, acting before the measured survival crosses, with its own threshold.
#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::agent {
namespace {

TEST(SupervisorForecast, NoForecastNoForecastChecks) {
  Supervisor s(test::plan(), test::options());
  const SupervisorDecision d = s.tick(test::healthy());
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_TRUE(std::isnan(d.s_p_forecast));
  EXPECT_FALSE(d.forecast_triggered);
}

TEST(SupervisorForecast, ReplansBeforeThePlanSurvivalCrosses) {
  // H_p = N(5700, 238.5^2): S_p(5000) is about 1, S_p(5500) about 0.8 < 0.85.
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 5000.0;
  in.task_energy_j = 100.0;  // the task check stays quiet
  {
    Supervisor s(test::plan(), test::options());
    EXPECT_EQ(s.tick(in).recourse, Recourse::kContinue);  // measured alone: nothing yet
  }
  Supervisor s(test::plan(), test::options());
  in.forecast_energy_j = 500.0;
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kReplan);
  EXPECT_TRUE(d.forecast_triggered);
  EXPECT_GT(d.s_p, 0.85);
  EXPECT_LT(d.s_p_forecast, 0.85);
  EXPECT_EQ(s.mode(), SupervisorMode::kHoldingForReplan);
}

TEST(SupervisorForecast, MeasuredCheckFiresFirstAndIsNotCalledAForecast) {
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 5600.0;  // S_p already below 0.85
  in.forecast_energy_j = 500.0;
  Supervisor s(test::plan(), test::options());
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kReplan);
  EXPECT_FALSE(d.forecast_triggered);
}

TEST(SupervisorForecast, GoesHomeOnTheForecastBattery) {
  // H_b = N(302400, 275^2) with delta_b 0.6: S_b(302000) ~ 0.93, S_b(302400 + 300) < 0.6.
  SupervisorInput in = test::healthy();
  in.battery_energy_j = 302000.0;
  in.forecast_energy_j = 800.0;
  Supervisor s(test::plan(), test::options());
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.return_reason, ReturnReason::kBattery);
  EXPECT_TRUE(d.forecast_triggered);
}

TEST(SupervisorForecast, ItsOwnThresholdsCanSwitchItOff) {
  SupervisorOptions o = test::options();
  o.forecast_delta_p = -1.0;
  o.forecast_delta_b = -1.0;
  o.forecast_delta_t = -1.0;
  SupervisorInput in = test::healthy();
  in.plan_energy_j = 5000.0;
  in.task_energy_j = 100.0;
  in.forecast_energy_j = 500.0;
  Supervisor s(test::plan(), o);
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_LT(d.s_p_forecast, 0.85);  // evaluated, reported, not acted on
}

TEST(SupervisorForecast, TheTaskCheckIsOffUnlessItsThresholdIsSet) {
  SupervisorInput in = test::healthy();
  in.task_energy_j = 900.0;
  in.forecast_energy_j = 400.0;
  Supervisor s(test::plan(), test::options());
  const SupervisorDecision d = s.tick(in);
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  EXPECT_FALSE(d.skip.has_value());
  EXPECT_LT(d.s_t_forecast, 0.5);
}

TEST(SupervisorForecast, SkipsATaskOnTheForecastTaskEnergy) {
  // T1's leg N(1000, 100^2), delta_t 0.5: E_t 900 measured is fine, 900 + 400 is not, and
  // Alg. 1 on the forecast energy gives T1 up (T2 and T3 are worth more).
  SupervisorInput in = test::healthy();
  in.task_energy_j = 900.0;
  in.distance_remaining_m = 30.0;
  in.trajectory_length_m = 60.0;
  in.forecast_energy_j = 400.0;
  SupervisorOptions o = test::options();
  o.forecast_delta_t = 0.5;
  Supervisor s(test::plan(), o);
  const SupervisorDecision d = s.tick(in);
  ASSERT_TRUE(d.skip.has_value());
  EXPECT_TRUE(d.forecast_triggered);
  EXPECT_GT(d.s_t, 0.5);
  EXPECT_LT(d.s_t_forecast, 0.5);
}

TEST(SupervisorForecast, RejectsAForecastThresholdAboveOne) {
  SupervisorOptions o = test::options();
  o.forecast_delta_b = 1.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace waverley::agent
