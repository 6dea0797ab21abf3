#include "waverley/agent/home_flight.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace waverley::agent {

HomeFlight::HomeFlight(const protocol::Vessel& vessel)
    : geometry_(vessel.hull),
      hull_(energy::HullModel::from(vessel.hull)),
      mass_inverse_(hull_.mass_matrix().inverse()),
      hotel_w_(vessel.hotel.mean_w),
      dt_(1.0 / std::max(vessel.control.rate_hz, 1.0)) {}

double HomeFlight::energy_j(Pilot pilot, const Eigen::Vector3d& eta, const Eigen::Vector3d& nu,
                            const Eigen::Vector2d& home, const Eigen::Vector2d& wind_to,
                            double gust_mps, double max_s) const {
  energy::VesselState state{eta, nu};
  pilot.transit(eta.head<2>(), home);
  // The mean load of a gusty wind is the rms wind's (docs/energy-model.md §3).
  const double mean = wind_to.norm();
  const double rms = std::hypot(mean, gust_mps);
  energy::EnvironmentState air;
  if (mean > 0.0) {
    air.wind_east = wind_to.x() / mean * rms;
    air.wind_north = wind_to.y() / mean * rms;
  }
  double energy = 0.0;
  const auto steps = static_cast<long>(max_s / dt_);
  for (long k = 0; k < steps; ++k) {
    const PilotStep step = pilot.step(state.eta, state.nu, dt_);
    if (step.arrived) return energy;
    const Eigen::Vector3d wind = energy::wind_load(geometry_, air, state.eta.z(), state.nu);
    state = energy::rk4_step(hull_, mass_inverse_, state, step.command.tau_achieved, wind, 0.0, 0.0,
                             dt_);
    state.eta.z() = energy::wrap_angle(state.eta.z());
    energy += (hotel_w_ + step.command.power_w) * dt_;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace waverley::agent
