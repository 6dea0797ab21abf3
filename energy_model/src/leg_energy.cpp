#include "waverley/energy_model/leg_energy.hpp"

#include "waverley/energy_model/dynamics.hpp"

namespace waverley::energy {

LegEnergyModel::LegEnergyModel(const protocol::Vessel& vessel)
    : vessel_(vessel),
      autopilot_(vessel, AllocationMode::kAutopilot),
      dp_(vessel, AllocationMode::kDynamicPositioning) {}

PowerBreakdown LegEnergyModel::power(const SampleModel& sample, const ReferenceState& s) const {
  // This is the Monte Carlo inner loop: one sin/cos per state, the wind rotated into the body
  // frame once and scaled per gust node (the gusts change its speed, not its direction).
  const EnvironmentState& env = sample.environment;
  const double cs = std::cos(s.psi), sn = std::sin(s.psi);
  const Vector3 nu_c{cs * env.current_east + sn * env.current_north,
                     -sn * env.current_east + cs * env.current_north, 0.0};
  const Vector3 hydro = required_force_body_current(sample.hull, s.nu, s.nu_dot, nu_c);
  const double air_x = cs * env.wind_east + sn * env.wind_north;
  const double air_y = -sn * env.wind_east + cs * env.wind_north;
  const double wind_speed = env.wind_speed();
  const ThrusterSet& set = thrusters(s.mode);
  GustNode nodes[3];
  const int count = gust_quadrature(wind_speed, env.gust_std, nodes);
  double propulsion = 0.0;
  for (int i = 0; i < count; ++i) {
    const double scale = wind_speed > 0.0 ? nodes[i].speed / wind_speed : 0.0;
    const Vector3 tau = hydro - wind_load_body(vessel_.hull, scale * air_x, scale * air_y, s.nu);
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
