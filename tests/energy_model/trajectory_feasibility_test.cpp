// A realistic-mode reference is only worth integrating if the vessel can follow it: in calm water
// the ASV's thrusters must deliver every state's required force exactly (its three thrusters span
// surge, sway and yaw), or the energy would be that of a turn the vessel cannot make.
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/energy_model/trajectory.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::energy {
namespace {

TEST(TrajectoryFeasibility, AsvRealisticLegsAreWithinItsThrust) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver(".")("waverley-asv"));
  const HullModel hull = HullModel::from(vessel.hull);
  const ThrusterSet autopilot(vessel, AllocationMode::kAutopilot);
  protocol::PlannerOptions planner;
  planner.mode = protocol::TrajectoryMode::kRealistic;
  for (double turn : {0.5, 1.5707963267948966, 3.141592653589793}) {
    planner.expected_turn_rad = turn;
    const TrajectoryOptions options =
        TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, planner);
    const Trajectory leg = leg_trajectory({0, 0}, {35, 12}, options);
    ASSERT_GT(leg.states.size(), 10u);
    for (const ReferenceState& s : leg.states) {
      const Vector3 tau = required_force(hull, s.nu, s.nu_dot, s.psi, 0, 0, Vector3::Zero());
      const AllocationResult a = autopilot.allocate(tau);
      EXPECT_LT((a.tau_achieved - tau).norm(), 1e-6 * (1.0 + tau.norm()))
          << "turn " << turn << " r " << s.nu[2] << " r_dot " << s.nu_dot[2] << " u " << s.nu[0];
    }
  }
}

}  // namespace
}  // namespace waverley::energy
