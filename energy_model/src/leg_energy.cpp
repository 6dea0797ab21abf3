#include "waverley/energy_model/leg_energy.hpp"

#include "waverley/energy_model/dynamics.hpp"

namespace waverley::energy {

LegEnergyModel::LegEnergyModel(const protocol::Vessel& vessel)
    : vessel_(vessel),
      autopilot_(vessel, AllocationMode::kAutopilot),
      dp_(vessel, AllocationMode::kDynamicPositioning) {}

PowerBreakdown LegEnergyModel::power(const SampleModel& sample, const ReferenceState& s) const {
  const EnvironmentState& env = sample.environment;
  const Vector3 hydro = required_force(sample.hull, s.nu, s.nu_dot, s.psi, env.current_east,
                                       env.current_north, Vector3::Zero());
  const ThrusterSet& set = thrusters(s.mode);
  GustNode nodes[3];
  const int count = gust_quadrature(env.wind_speed(), env.gust_std, nodes);
  double propulsion = 0.0;
  for (int i = 0; i < count; ++i) {
    const EnvironmentState gust = count == 1 ? env : env.with_wind_speed(nodes[i].speed);
    const Vector3 tau = hydro - wind_load(vessel_.hull, gust, s.psi, s.nu);
    propulsion += nodes[i].weight * set.electrical_power_w(set.allocate_thrust(tau));
  }
  return {propulsion * sample.power_scale, sample.hotel_w};
}

double LegEnergyModel::energy_j(const SampleModel& sample, const Trajectory& trajectory) const {
  double energy = 0.0;
  for (const ReferenceState& s : trajectory.states) {
    energy += power(sample, s).total_w() * s.duration_s;
  }
  return energy;
}

}  // namespace waverley::energy
