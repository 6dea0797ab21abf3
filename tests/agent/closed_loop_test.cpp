// The blocks in one loop against energy_model's 3-DOF dynamics of the trial ASV (nominal
// coefficients, calm water, perfect navigation): LOS -> autopilot -> allocation (autopilot
// configuration) to a waypoint, then DP -> allocation (DP configuration) holding it. Not the
// simulator (that comes with the agent binary), but the gains, signs and frames all have to
// agree for this to arrive and hold.
#include "waverley/agent/allocation.hpp"
#include "waverley/agent/angles.hpp"
#include "waverley/agent/autopilot.hpp"
#include "waverley/agent/dp_controller.hpp"
#include "waverley/agent/los_guidance.hpp"
#include "waverley/energy_model/dynamics.hpp"

#include "agent_test_support.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace waverley::agent {
namespace {

TEST(ClosedLoop, TransitsToAWaypointThenHoldsItInDp) {
  const protocol::Vessel asv = test::preset("waverley-asv");
  const energy::HullModel hull = energy::HullModel::from(asv.hull);
  const Eigen::Matrix3d m_inv = hull.mass_matrix().inverse();
  const double dt = 1.0 / asv.control.rate_hz;

  LosGuidance los(LosOptions::FromVessel(asv));
  Autopilot autopilot(AutopilotOptions::FromVessel(asv));
  DpController dp(DpOptions::FromVessel(asv));
  const ModeAllocator allocator(asv);

  const Eigen::Vector2d target(30.0, 20.0);
  energy::VesselState state;
  state.eta = {0.0, 0.0, kPi - 0.2};  // starts facing away: turn first (pi/5 rule), then go
  los.set_target({0.0, 0.0}, target);

  double t = 0.0, peak_u = 0.0, u_after_turn_sq = 0.0;
  int cruise_samples = 0;
  bool arrived = false, gated_at_start = false;
  for (; t < 200.0 && !arrived; t += dt) {
    const LosOutput g = los.update(state.eta.head<2>(), state.eta.z(), state.nu.x());
    if (t < 1.0 && g.u_d == 0.0) gated_at_start = true;
    arrived = g.reached;
    const Eigen::Vector3d tau =
        autopilot.update(g.u_d, state.nu.x(), g.psi_d, state.eta.z(), state.nu.z(), dt);
    const ThrustCommand c = allocator.allocate(AllocationMode::kAutopilot, tau);
    ASSERT_LE(c.thrust_n.cwiseAbs().maxCoeff(), 80.0 + 1e-9);
    // The bow thruster (30 N) helps only when a yaw demand beyond the aft pair's 24 N m makes
    // the QP trade sway slack for moment.
    ASSERT_LE(std::abs(c.thrust_n(0)), 30.0 + 1e-9);
    state =
        energy::rk4_step(hull, m_inv, state, c.tau_achieved, Eigen::Vector3d::Zero(), 0.0, 0.0, dt);
    state.eta.z() = wrap_angle(state.eta.z());
    peak_u = std::max(peak_u, state.nu.x());
    if (g.distance_m > 10.0 && std::abs(g.psi_e) < 0.05 && t > 20.0) {
      u_after_turn_sq += (state.nu.x() - 0.7) * (state.nu.x() - 0.7);
      ++cruise_samples;
    }
  }
  ASSERT_TRUE(arrived);
  EXPECT_TRUE(gated_at_start);
  EXPECT_LE((state.eta.head<2>() - target).norm(), 2.5 + 0.1);
  ASSERT_GT(cruise_samples, 100);
  // Cruise speed: the surge PID (Ki 5 against ~28 N of drag at 0.7 m/s) arrives at 0.665 m/s
  // after 60 s, still closing in; no overshoot.
  EXPECT_NEAR(state.nu.x(), 0.7, 0.05);
  EXPECT_LT(peak_u, 0.7 * 1.05);
  EXPECT_LT(std::sqrt(u_after_turn_sq / cruise_samples), 0.1);

  // Hold the waypoint, facing north, for 60 s in the DP configuration.
  const Eigen::Vector3d hold(target.x(), target.y(), kPi / 2);
  double worst_late = 0.0;
  bool bow_used = false;
  for (double h = 0.0; h < 90.0; h += dt) {
    const Eigen::Vector3d tau = dp.update(hold, state.eta, state.nu, dt);
    const ThrustCommand c = allocator.allocate(AllocationMode::kDynamicPositioning, tau);
    if (std::abs(c.thrust_n(0)) > 0.5) bow_used = true;
    state =
        energy::rk4_step(hull, m_inv, state, c.tau_achieved, Eigen::Vector3d::Zero(), 0.0, 0.0, dt);
    state.eta.z() = wrap_angle(state.eta.z());
    if (h > 60.0) worst_late = std::max(worst_late, (state.eta.head<2>() - target).norm());
  }
  EXPECT_TRUE(bow_used);
  EXPECT_LT(worst_late, 0.3);
  EXPECT_LT(std::abs(wrap_angle(state.eta.z() - kPi / 2)), asv.control.hold_yaw_tolerance_rad);
}

}  // namespace
}  // namespace waverley::agent
