#include "waverley/simulation/thrusters.hpp"

#include "sim_test_support.hpp"
#include "waverley/energy_model/power_curve.hpp"
#include "waverley/energy_model/thruster_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace waverley::simulation {
namespace {

using energy::AllocationMode;

using test::kStep;

TEST(ThrustFromDuty, InvertsTheAllocatorsDutyCycle) {
  for (const char* name : {"waverley-asv", "otter"}) {
    const protocol::Vessel vessel = test::preset(name);
    const energy::ThrusterSet set(vessel, AllocationMode::kAutopilot);
    int checked = 0;
    for (int i = 0; i < set.size(); ++i) {
      const protocol::Thruster& t = vessel.thrusters[static_cast<std::size_t>(i)];
      for (int k = 0; k <= 200; ++k) {
        const double f = t.f_min_n + (t.f_max_n - t.f_min_n) * k / 200.0;
        const double duty = set.duty_cycle(i, f);
        if (duty == 0.0) {
          EXPECT_EQ(thrust_from_duty(t, duty), 0.0);
          continue;
        }
        if (std::abs(duty) >= 1.0) continue;  // clamped: the thrust is not recoverable
        EXPECT_NEAR(thrust_from_duty(t, duty), f, 1e-9 * (1.0 + std::abs(f)))
            << name << " thruster " << i << " f " << f;
        ++checked;
      }
    }
    EXPECT_GT(checked, 100) << name;
  }
}

TEST(ThrustFromDuty, DeadBandGivesNoThrust) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const protocol::Thruster& port = vessel.thrusters[1];
  // Dead band 50 of 255: any |duty| below 50/255 is 0 thrust, either sign.
  EXPECT_EQ(thrust_from_duty(port, 0.19), 0.0);
  EXPECT_EQ(thrust_from_duty(port, -0.19), 0.0);
  // Just above it: (51 - 40) / 2.444 N.
  EXPECT_NEAR(thrust_from_duty(port, 51.0 / 255.0), 11.0 / 2.444, 1e-9);
  EXPECT_NEAR(thrust_from_duty(port, -51.0 / 255.0), -11.0 / 2.444, 1e-9);
}

TEST(ThrustFromDuty, SaturatesAtTheThrustLimits) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  // Full duty on the port thruster would be (255 - 40) / 2.444 = 88 N; the limit is 80 N.
  EXPECT_DOUBLE_EQ(thrust_from_duty(vessel.thrusters[1], 1.0), 80.0);
  EXPECT_DOUBLE_EQ(thrust_from_duty(vessel.thrusters[1], -1.0), -80.0);
  // Beyond 1 the duty is clamped.
  EXPECT_DOUBLE_EQ(thrust_from_duty(vessel.thrusters[1], 3.0), 80.0);
  const protocol::Vessel otter = test::preset("otter");
  // Otter: k n^2 at n_max = 103.9 rad/s is 119.6 N forward, 69.6 N reverse limited to 66.7 N.
  EXPECT_NEAR(thrust_from_duty(otter.thrusters[0], 1.0), 0.01108 * 103.9 * 103.9, 1e-9);
  EXPECT_DOUBLE_EQ(thrust_from_duty(otter.thrusters[0], -1.0), -66.7);
}

TEST(ThrusterBank, FirstOrderLagReaches63PercentAtOneTimeConstant) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  for (auto& t : vessel.thrusters) t.time_constant_s = 0.5;
  ThrusterBank bank(vessel, kStep);
  const energy::ThrusterSet set(vessel, AllocationMode::kAutopilot);
  const double target = 40.0;
  bank.command(AllocationMode::kAutopilot, {0.0, set.duty_cycle(1, target), 0.0});
  ASSERT_NEAR(bank.commanded_n()(1), target, 1e-9);
  for (int k = 0; k < 60; ++k) bank.step();  // 0.5 s
  EXPECT_NEAR(bank.thrust_n()(1) / target, 1.0 - std::exp(-1.0), 1e-12);
  for (int k = 0; k < 60 * 9; ++k) bank.step();  // 5 s: settled
  EXPECT_NEAR(bank.thrust_n()(1), target * (1.0 - std::exp(-10.0)), 1e-9);
  EXPECT_EQ(bank.thrust_n()(0), 0.0);
}

TEST(ThrusterBank, MeanThrustOverAStepIsTheLagsExactMean) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  for (auto& t : vessel.thrusters) t.time_constant_s = 0.1;
  ThrusterBank bank(vessel, kStep);
  bank.command(AllocationMode::kAutopilot, {0.0, 1.0, 0.0});  // 80 N
  bank.step();
  // integral_0^h fc (1 - e^(-t/tau)) dt / h.
  const double tau = 0.1, h = kStep;
  const double expected = 80.0 * (1.0 - tau / h * (1.0 - std::exp(-h / tau)));
  EXPECT_NEAR(bank.mean_thrust_n()(1), expected, 1e-9);
  EXPECT_LT(bank.mean_thrust_n()(1), bank.thrust_n()(1));
}

TEST(ThrusterBank, NoLagFollowsTheCommandAtOnce) {
  protocol::Vessel vessel = test::preset("otter");
  for (auto& t : vessel.thrusters) t.time_constant_s = 0.0;
  ThrusterBank bank(vessel, kStep);
  bank.command(AllocationMode::kAutopilot, {0.5, -0.5});
  bank.step();
  EXPECT_NEAR(bank.thrust_n()(0), 0.01108 * 51.95 * 51.95, 1e-9);
  EXPECT_NEAR(bank.mean_thrust_n()(1), -0.006445 * 51.95 * 51.95, 1e-9);
}

TEST(ThrusterBank, BodyForceUsesTheCommandedModesAzimuths) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  for (auto& t : vessel.thrusters) t.time_constant_s = 0.0;
  ThrusterBank bank(vessel, kStep);
  const std::vector<double> duty = {0.5, 0.5, 0.5};
  for (AllocationMode mode : {AllocationMode::kAutopilot, AllocationMode::kDynamicPositioning}) {
    bank.command(mode, duty);
    bank.step();
    const energy::ThrusterSet set(vessel, mode);
    const Eigen::Vector3d expected = set.configuration() * bank.mean_thrust_n();
    EXPECT_TRUE(bank.body_force().isApprox(expected, 1e-12));
  }
  // In DP the aft thrusters at -/+45 deg push the same amount forward as the autopilot's
  // cos(45 deg) share: the surge forces differ.
  bank.command(AllocationMode::kAutopilot, duty);
  bank.step();
  const double surge_ap = bank.body_force()(0);
  bank.command(AllocationMode::kDynamicPositioning, duty);
  bank.step();
  EXPECT_NEAR(bank.body_force()(0), surge_ap * std::cos(std::numbers::pi / 4.0), 1e-9);
}

TEST(ThrusterBank, PowerIsTheCurvesAtTheMeanThrustTimesTheScale) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  ThrusterBank bank(vessel, kStep);
  bank.command(AllocationMode::kAutopilot, {0.4, 0.6, -0.6});
  for (int k = 0; k < 10; ++k) bank.step();
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) {
    expected += energy::thruster_power_w(vessel.thrusters[static_cast<std::size_t>(i)].power,
                                         bank.mean_thrust_n()(i));
  }
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(bank.electrical_power_w(1.1), 1.1 * expected, 1e-9);
}

TEST(ThrusterBank, LimitPowerScalesTheDeliveredThrustToFit) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  ThrusterBank bank(vessel, kStep);
  bank.command(AllocationMode::kAutopilot, {0.5, -0.8, 0.8});
  for (int k = 0; k < 120; ++k) bank.step();
  const double full_power = bank.electrical_power_w(1.0);
  const energy::QpVector full = bank.mean_thrust_n();
  const Eigen::Vector3d full_force = bank.body_force();
  ASSERT_GT(full_power, 400.0);
  EXPECT_EQ(bank.limit_power(2.0 * full_power, 1.0), 1.0);  // fits: untouched
  EXPECT_EQ(bank.mean_thrust_n(), full);
  const double factor = bank.limit_power(300.0, 1.0);
  EXPECT_GT(factor, 0.0);
  EXPECT_LT(factor, 1.0);
  EXPECT_LE(bank.electrical_power_w(1.0), 300.0);
  EXPECT_GT(bank.electrical_power_w(1.0), 299.99);
  EXPECT_TRUE(bank.mean_thrust_n().isApprox(factor * full, 1e-12));
  EXPECT_TRUE(bank.body_force().isApprox(factor * full_force, 1e-12));
  // The lag state is held back too, so the reported thrust is the delivered one.
  EXPECT_LT(bank.thrust_n()(2), bank.commanded_n()(2));
  EXPECT_EQ(bank.limit_power(0.0, 1.0), 0.0);
  EXPECT_TRUE(bank.mean_thrust_n().isZero());
}

TEST(ThrusterBank, LimitPowerWithUnequalExponentsStillFits) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  vessel.thrusters[0].power.exponent = 1.2;
  vessel.thrusters[1].power.exponent = 1.9;
  vessel.thrusters[2].power.dead_band_n = 30.0;
  ThrusterBank bank(vessel, kStep);
  bank.command(AllocationMode::kAutopilot, {0.9, -0.8, 0.8});
  for (int k = 0; k < 120; ++k) bank.step();
  ASSERT_GT(bank.electrical_power_w(1.0), 500.0);
  const double factor = bank.limit_power(250.0, 1.0);
  EXPECT_GT(factor, 0.0);
  EXPECT_LE(bank.electrical_power_w(1.0), 250.0);
}

TEST(ThrusterBank, PowerOffIsForGood) {
  ThrusterBank bank(test::preset("waverley-asv"), kStep);
  bank.command(AllocationMode::kAutopilot, {0.0, 0.8, 0.8});
  for (int k = 0; k < 100; ++k) bank.step();
  ASSERT_GT(bank.thrust_n()(1), 10.0);
  bank.power_off();
  bank.command(AllocationMode::kAutopilot, {0.0, 0.8, 0.8});
  bank.step();
  EXPECT_TRUE(bank.thrust_n().isZero());
  EXPECT_TRUE(bank.body_force().isZero());
  EXPECT_EQ(bank.electrical_power_w(1.0), 0.0);
}

TEST(ThrusterBank, RejectsAWrongNumberOfDuties) {
  ThrusterBank bank(test::preset("waverley-asv"), kStep);
  EXPECT_THROW(bank.command(AllocationMode::kAutopilot, {0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(bank.command(AllocationMode::kAutopilot, {0.1, NAN, 0.0}), std::invalid_argument);
  EXPECT_NO_THROW(bank.command(AllocationMode::kAutopilot, std::vector<double>{}));
}

}  // namespace
}  // namespace waverley::simulation
