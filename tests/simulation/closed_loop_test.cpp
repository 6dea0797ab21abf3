// The plant under the agent's own controller and allocator: the duties the allocator computes
// reproduce its force on the plant, and the transit autopilot holds cruise speed and heading on a
// drawn (not nominal) vessel in wind.
#include "sim_test_support.hpp"
#include "waverley/agent/allocation.hpp"
#include "waverley/agent/autopilot.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/simulation/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace waverley::simulation {
namespace {

using energy::AllocationMode;

std::vector<double> duties(const agent::ThrustCommand& t) {
  return std::vector<double>(t.duty.data(), t.duty.data() + t.duty.size());
}

TEST(ClosedLoop, AllocatorDutiesReproduceItsForceOnThePlant) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const agent::ModeAllocator allocator(vessel);
  for (AllocationMode mode : {AllocationMode::kAutopilot, AllocationMode::kDynamicPositioning}) {
    // Demands that keep every thruster out of its dead band.
    const Eigen::Vector3d tau(30.0, mode == AllocationMode::kAutopilot ? 0.0 : 8.0, 6.0);
    const agent::ThrustCommand t = allocator.allocate(mode, tau);
    SimulatedPlant plant(vessel, test::ideal_options());
    plant.write(test::command(duties(t), mode));
    plant.read(3.0);  // thirty lag time constants
    for (int i = 0; i < allocator.thrusters(); ++i) {
      if (t.duty(i) == 0.0) continue;
      EXPECT_NEAR(plant.thrusters().thrust_n()(i), t.thrust_n(i), 1e-3) << i;
    }
    EXPECT_LT((plant.thrusters().body_force() - t.tau_achieved).norm(), 0.05 + 0.02 * tau.norm());
  }
}

TEST(ClosedLoop, AutopilotHoldsCruiseSpeedAndHeadingOnADrawnVesselInWind) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  PlantOptions o;
  o.seed = 5;
  o.sensors.noise_scale = 0.0;
  o.weather.wind_speed_mps = 2.0;
  o.weather.wind_from_deg = 0.0;
  o.weather.gust_std_mps = 0.3;
  // A 0.3 rad heading step: a full-authority turn would ask both aft thrusters for 80 N, more
  // than the 7 Ah battery can deliver through its internal resistance (P_max ~ 820 W).
  o.initial_psi_rad = 0.7;
  SimulatedPlant plant(vessel, o);
  agent::Autopilot autopilot(agent::AutopilotOptions::FromVessel(vessel));
  const agent::ModeAllocator allocator(vessel);
  const double u_d = vessel.control.cruise_speed_mps, psi_d = 1.0, dt = 0.05;
  double u_error = 0.0, psi_error = 0.0;
  int n = 0;
  for (int k = 1; k <= 20 * 120; ++k) {
    plant.read(k * dt);
    const Eigen::Vector3d tau =
        autopilot.update(u_d, plant.nu()(0), psi_d, plant.eta()(2), plant.nu()(2), dt);
    plant.write(test::command(duties(allocator.allocate(AllocationMode::kAutopilot, tau))));
    if (k > 20 * 60) {
      u_error += std::abs(plant.nu()(0) - u_d);
      psi_error += std::abs(energy::wrap_angle(plant.eta()(2) - psi_d));
      ++n;
    }
  }
  ASSERT_FALSE(plant.battery().depleted());
  EXPECT_LT(u_error / n, 0.02);
  EXPECT_LT(psi_error / n, 0.02);
  // Cruise power in the range the energy model predicts for this vessel (~100-200 W).
  EXPECT_GT(plant.battery().energy_used_j() / plant.time_s(), 60.0);
  EXPECT_LT(plant.battery().energy_used_j() / plant.time_s(), 300.0);
}

}  // namespace
}  // namespace waverley::simulation
