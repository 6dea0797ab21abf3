#include "waverley/agent/allocation.hpp"

#include "agent_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::agent {
namespace {

class Allocation : public ::testing::Test {
 protected:
  protocol::Vessel asv = test::preset("waverley-asv");
  ModeAllocator allocator{asv};

  void expect_within_limits(const ThrustCommand& c) {
    ASSERT_EQ(c.thrust_n.size(), 3);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(c.thrust_n(i), asv.thrusters[i].f_min_n - 1e-9) << i;
      EXPECT_LE(c.thrust_n(i), asv.thrusters[i].f_max_n + 1e-9) << i;
      EXPECT_GE(c.duty(i), -1.0);
      EXPECT_LE(c.duty(i), 1.0);
      if (c.duty(i) != 0.0) {
        EXPECT_EQ(std::signbit(c.duty(i)), std::signbit(c.thrust_n(i)));
      }
    }
  }
};

// Pure surge: in the autopilot configuration the aft pair pushes straight ahead and the bow
// thruster idles; in the DP configuration (aft pair at -45 / +45 deg) both aft thrusters must
// give 20 / (2 cos 45) = 14.1 N with their sway components cancelling.
TEST_F(Allocation, ModePicksTheConfigurationForSurge) {
  const Eigen::Vector3d tau(20.0, 0.0, 0.0);
  const ThrustCommand ap = allocator.allocate(AllocationMode::kAutopilot, tau);
  const ThrustCommand dp = allocator.allocate(AllocationMode::kDynamicPositioning, tau);
  EXPECT_EQ(ap.mode, AllocationMode::kAutopilot);
  EXPECT_EQ(dp.mode, AllocationMode::kDynamicPositioning);
  expect_within_limits(ap);
  expect_within_limits(dp);
  EXPECT_NEAR(ap.thrust_n(0), 0.0, 1e-2);
  EXPECT_NEAR(ap.thrust_n(1), 10.0, 1e-2);
  EXPECT_NEAR(ap.thrust_n(2), 10.0, 1e-2);
  EXPECT_NEAR(dp.thrust_n(1), 20.0 / std::sqrt(2.0), 0.05);
  EXPECT_NEAR(dp.thrust_n(2), 20.0 / std::sqrt(2.0), 0.05);
  EXPECT_GT((ap.thrust_n - dp.thrust_n).norm(), 5.0);
  EXPECT_LT((ap.tau_achieved - tau).norm(), 0.05);  // finite-slack QP: O(W/Q) shortfall
  EXPECT_LT((dp.tau_achieved - tau).norm(), 0.05);
  EXPECT_FALSE(ap.saturated);
  // Same force, more thrust: the DP configuration costs more power for transit.
  EXPECT_GT(dp.power_w, ap.power_w);
  EXPECT_NEAR(ap.power_w, allocator.set(AllocationMode::kAutopilot).electrical_power_w(ap.thrust_n),
              1e-12);
  EXPECT_GT(ap.duty(1), 0.0);
}

// Demands within the thrust limits are delivered (to the finite-slack QP's O(W/Q) shortfall) in
// both configurations, with different thruster use.
TEST_F(Allocation, DemandsWithinLimitsAreTrackedInBothModes) {
  for (const Eigen::Vector3d& tau :
       {Eigen::Vector3d(0.0, 10.0, 0.0), Eigen::Vector3d(5.0, -4.0, 3.0),
        Eigen::Vector3d(-8.0, 0.0, -2.0), Eigen::Vector3d(0.0, 0.0, 6.0)}) {
    const ThrustCommand ap = allocator.allocate(AllocationMode::kAutopilot, tau);
    const ThrustCommand dp = allocator.allocate(AllocationMode::kDynamicPositioning, tau);
    expect_within_limits(ap);
    expect_within_limits(dp);
    // The finite-slack QP under-delivers by O(W/Q): about 1 % here, which the PIDs' integrators
    // take up on the vessel.
    EXPECT_LT((ap.tau_achieved - tau).norm(), 0.02 * tau.norm() + 0.01) << tau.transpose();
    EXPECT_LT((dp.tau_achieved - tau).norm(), 0.02 * tau.norm() + 0.01) << tau.transpose();
    EXPECT_GT((ap.thrust_n - dp.thrust_n).norm(), 1.0) << tau.transpose();
  }
  // Sway in the autopilot configuration: only the bow thruster makes sway, Y = f_0 = 10 N with
  // N = 0.7 f_0 = 7 N m, which the aft pair cancels by differential thrust:
  // N = -0.15 f_port + 0.15 f_stbd = -7 and f_port + f_stbd = 0 -> f_port = 23.3, f_stbd = -23.3.
  const ThrustCommand sway = allocator.allocate(AllocationMode::kAutopilot, {0.0, 10.0, 0.0});
  EXPECT_NEAR(sway.thrust_n(0), 10.0, 0.1);
  EXPECT_NEAR(sway.thrust_n(1) + sway.thrust_n(2), 0.0, 0.05);
  EXPECT_NEAR(sway.thrust_n(1), 7.0 / 0.3, 0.3);
}

TEST_F(Allocation, SaturatesWithinLimitsWhenTheDemandIsUnattainable) {
  for (AllocationMode mode : {AllocationMode::kAutopilot, AllocationMode::kDynamicPositioning}) {
    const ThrustCommand c = allocator.allocate(mode, {500.0, 0.0, 0.0});
    expect_within_limits(c);
    EXPECT_TRUE(c.saturated);
    EXPECT_LT(c.tau_achieved.x(), 500.0);
    EXPECT_GT(c.tau_achieved.x(), 100.0);  // the aft pair gives what it can
  }
  const ThrustCommand zero =
      allocator.allocate(AllocationMode::kAutopilot, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(zero.power_w, 0.0);
  EXPECT_EQ(zero.duty.cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(Allocation, ExactTrackingOption) {
  AllocatorOptions o;
  o.exact_tracking = true;
  ModeAllocator exact(asv, o);
  const Eigen::Vector3d tau(20.0, 0.0, 1.0);
  EXPECT_LT((exact.allocate(AllocationMode::kAutopilot, tau).tau_achieved - tau).norm(), 1e-9);
}

}  // namespace
}  // namespace waverley::agent
