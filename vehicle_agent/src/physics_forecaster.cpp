#include "waverley/agent/physics_forecaster.hpp"

#include "waverley/protocol/invalid.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waverley::agent {
namespace {

// Body [X, Y, N] -> [east, north, N] at heading psi (and back with -psi).
Eigen::Vector3d rotate(const Eigen::Vector3d& v, double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

}  // namespace

bool PhysicsForecasterOptions::IsValid(std::string* error) const {
  if (!(step_s > 0.0)) return invalid(error, "step_s must be > 0");
  if (!(disturbance_time_constant_s > 0.0)) {
    return invalid(error, "disturbance_time_constant_s must be > 0");
  }
  if (!(power_time_constant_s > 0.0)) return invalid(error, "power_time_constant_s must be > 0");
  return true;
}

PhysicsForecaster::PhysicsForecaster(const protocol::Vessel& vessel,
                                     PhysicsForecasterOptions options)
    : options_(options),
      hull_(energy::HullModel::from(vessel.hull)),
      mass_inverse_(hull_.mass_matrix().inverse()),
      hotel_w_(vessel.hotel.mean_w) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("physics forecaster: " + error);
}

void PhysicsForecaster::reset() {
  last_.reset();
  disturbance_earth_.setZero();
  measured_thrust_power_w_ = curve_power_w_ = 0.0;
}

double PhysicsForecaster::power_scale() const {
  if (!(curve_power_w_ > 1e-3)) return 1.0;  // nothing measured under thrust yet
  return std::clamp(measured_thrust_power_w_ / curve_power_w_, 0.5, 2.0);
}

void PhysicsForecaster::observe(const ForecastObservation& now) {
  const double dt = options_.step_s;
  const double power_gain = 1.0 - std::exp(-dt / options_.power_time_constant_s);
  measured_thrust_power_w_ +=
      power_gain * (std::max(0.0, now.power_w - hotel_w_) - measured_thrust_power_w_);
  curve_power_w_ += power_gain * (now.curve_power_w - curve_power_w_);
  if (last_) {
    // The load over the last step, under the command that was in force during it.
    const Eigen::Vector3d nu_dot = (now.nu - last_->nu) / dt;
    const Eigen::Vector3d nu_mid = 0.5 * (now.nu + last_->nu);
    const Eigen::Vector3d unexplained = hull_.inertia_force(nu_dot) + hull_.coriolis_force(nu_mid) +
                                        hull_.damping_force(nu_mid) - last_->tau;
    const double gain = 1.0 - std::exp(-dt / options_.disturbance_time_constant_s);
    disturbance_earth_ += gain * (rotate(unexplained, last_->eta.z()) - disturbance_earth_);
  }
  last_ = now;
}

void PhysicsForecaster::forecast(Pilot pilot, int steps, EnergyForecast& out) {
  out.step_s = options_.step_s;
  out.arrival_step = -1;
  out.energy_j.clear();
  out.power_w.clear();
  if (!last_) return;
  const double dt = options_.step_s;
  const double scale = power_scale();
  energy::VesselState state{last_->eta, last_->nu};
  Eigen::Vector3d tau = last_->tau;
  double power = last_->power_w;
  double energy = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d load = rotate(disturbance_earth_, -state.eta.z());
    state = energy::rk4_step(hull_, mass_inverse_, state, tau, load, 0.0, 0.0, dt);
    state.eta.z() = energy::wrap_angle(state.eta.z());
    const PilotStep step = pilot.step(state.eta, state.nu, dt);
    const double next_power = hotel_w_ + scale * step.command.power_w;
    energy += 0.5 * (power + next_power) * dt;
    out.energy_j.push_back(energy);
    out.power_w.push_back(next_power);
    power = next_power;
    tau = step.command.tau_achieved;
    if (step.arrived) {
      out.arrival_step = k;
      break;
    }
  }
}

}  // namespace waverley::agent
