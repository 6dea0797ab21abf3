#include "waverley/energy_model/known_world.hpp"

namespace waverley::energy {

protocol::Vessel known_vessel(const protocol::Vessel& vessel, const SampleModel& truth) {
  protocol::Vessel out = vessel;
  protocol::Hull& h = out.hull;
  const HullModel& t = truth.hull;
  h.mass_kg = t.m;
  h.x_g_m = t.xg;
  h.inertia_z_kgm2 = t.iz;
  h.x_udot = t.xudot;
  h.y_vdot = t.yvdot;
  h.y_rdot = t.yrdot;
  h.n_vdot = t.nvdot;
  h.n_rdot = t.nrdot;
  h.x_u = t.xu;
  h.y_v = t.yv;
  h.y_r = t.yr;
  h.n_v = t.nv;
  h.n_r = t.nr;
  h.x_uu = t.xuu;
  h.y_vv = t.yvv;
  h.n_rr = t.nrr;
  // The power scale multiplies the thrusters' summed electrical power (ThrusterSet), so scaling
  // every curve's coefficients is the same model.
  for (protocol::Thruster& thruster : out.thrusters) {
    thruster.power.k_forward *= truth.power_scale;
    thruster.power.k_reverse *= truth.power_scale;
  }
  out.hotel = {truth.hotel_w, 0.0};
  out.uncertainty.added_mass_sigma = 0.0;
  out.uncertainty.damping_sigma = 0.0;
  out.uncertainty.power_curve_sigma = 0.0;
  out.uncertainty.identified = {};
  out.battery.capacity_std_j = 0.0;
  return out;
}

protocol::Environment known_environment(protocol::Environment environment) {
  environment.wind_speed_sigma = 0.0;
  environment.wind_direction_sigma_deg = 0.0;
  environment.current_speed_sigma = 0.0;
  environment.current_direction_sigma_deg = 0.0;
  return environment;
}

}  // namespace waverley::energy
