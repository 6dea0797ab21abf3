#include "waverley/energy_model/scenario.hpp"

#include "waverley/energy_model/random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace waverley::energy {

ScenarioDraw draw_scenario(std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  ScenarioDraw d;
  for (double& z : d.hydro) z = rng.normal();
  d.power = rng.normal();
  d.hotel = rng.normal();
  d.wind_speed = rng.normal();
  d.wind_direction = rng.normal();
  d.current_speed = rng.normal();
  d.current_direction = rng.normal();
  return d;
}

SampleModel nominal_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env) {
  SampleModel s;
  s.hull = HullModel::from(vessel.hull);
  s.hotel_w = vessel.hotel.mean_w;
  s.environment = EnvironmentState::nominal(env);
  return s;
}

SampleModel make_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env,
                              const ScenarioDraw& d) {
  SampleModel s = nominal_sample_model(vessel, env);
  const auto& u = vessel.uncertainty;
  auto added = [&](int i) { return std::exp(u.added_mass_sigma * d.hydro[i]); };
  auto damp = [&](int i) { return std::exp(u.damping_sigma * d.hydro[i]); };
  HullModel& h = s.hull;
  h.xudot *= added(0);
  h.yvdot *= added(1);
  // Y_rdot and N_vdot are one coupling term of the added-mass matrix, which is symmetric for a
  // body in an ideal fluid at rest: scaling them by independent factors would make M asymmetric
  // (and the sampled M_A unphysical). They share draw 2; draw 3 is kept unused so that the draw
  // layout, and every other coefficient's factor, stays the same.
  h.yrdot *= added(2);
  h.nvdot *= added(2);
  h.nrdot *= added(4);
  h.xu *= damp(5);
  h.yv *= damp(6);
  h.yr *= damp(7);
  h.nv *= damp(8);
  h.nr *= damp(9);
  h.xuu *= damp(10);
  h.yvv *= damp(11);
  h.nrr *= damp(12);
  s.power_scale = std::exp(u.power_curve_sigma * d.power);
  s.hotel_w = std::max(0.0, vessel.hotel.mean_w + vessel.hotel.std_w * d.hotel);

  s.environment = EnvironmentState::nominal(drawn_environment(env, d));
  return s;
}

protocol::Environment drawn_environment(const protocol::Environment& env, const ScenarioDraw& d) {
  protocol::Environment e = env;
  e.wind_speed_mps *= std::exp(env.wind_speed_sigma * d.wind_speed);
  e.wind_from_deg += env.wind_direction_sigma_deg * d.wind_direction;
  e.current_speed_mps *= std::exp(env.current_speed_sigma * d.current_speed);
  e.current_to_deg += env.current_direction_sigma_deg * d.current_direction;
  return e;
}

}  // namespace waverley::energy
