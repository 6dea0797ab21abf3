// One Monte Carlo scenario: the uncertain vessel and environment of one possible world. A draw is
// a vector of standard normals from stream `index` of the seed; applying it to a vessel gives the
// SampleModel. Every leg and every vehicle of a mission uses the same draw for a scenario (common
// random numbers), so a plan's energy distribution is the per-scenario sum over its legs.
//
// Distributions (documented in docs/energy-model.md):
//  - each added-mass and damping derivative: nominal * exp(sigma z), independent per coefficient,
//    sigma = vessel.uncertainty.{added_mass,damping}_sigma (log-normal, median = identified value);
//    Y_rdot and N_vdot share one factor so that the sampled mass matrix stays symmetric;
//  - power curve: one factor exp(sigma_pc z) on every thruster's power;
//  - hotel load: N(mean_w, std_w), truncated at 0;
//  - wind speed: mean * exp(sigma_w z) and direction + sigma_dir z; current likewise.
#pragma once

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <array>
#include <cstdint>

namespace waverley::energy {

struct ScenarioDraw {
  static constexpr int kHydro = 13;  // 5 added-mass + 8 damping derivatives
  std::array<double, kHydro> hydro{};
  double power = 0.0, hotel = 0.0;
  double wind_speed = 0.0, wind_direction = 0.0;
  double current_speed = 0.0, current_direction = 0.0;
};

ScenarioDraw draw_scenario(std::uint64_t seed, std::uint64_t index);

struct SampleModel {
  HullModel hull;
  double power_scale = 1.0;
  double hotel_w = 0.0;
  EnvironmentState environment;
};

SampleModel make_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env,
                              const ScenarioDraw& draw);
// The scenario's weather: the forecast's mean wind and current with the draw's forecast errors
// (speeds scaled by exp(sigma z), directions turned by sigma z); the gust level as forecast.
protocol::Environment drawn_environment(const protocol::Environment& env, const ScenarioDraw& draw);
// The identified (nominal) vessel in the mean environment.
SampleModel nominal_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env);

}  // namespace waverley::energy
