#include "waverley/agent/physics_forecaster.hpp"

#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/invalid.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waverley::agent {
namespace {

// A step's largest duty change for the command to count as steady.
constexpr double kSteadyDutyChange = 0.02;

// The measured thruster power within a quarter (and 10 W) of the curves' at the command: the
// thrust was what the command asked.
bool delivered_power(double measured_w, double curve_w) {
  return std::abs(measured_w - curve_w) < 0.25 * curve_w + 10.0;
}

// Body [X, Y, N] -> [east, north, N] at heading psi (and back with -psi).
Eigen::Vector3d rotate(const Eigen::Vector3d& v, double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

// The residual predictor's duty inputs (all but the first), zero while no command is known.
template <typename Duty>
void set_duties(Eigen::VectorXd& x, const Duty& duty) {
  const Eigen::Index n = x.size() - 1;
  if (duty.size() == n) {
    x.tail(n) = duty;
  } else {
    x.tail(n).setZero();
  }
}

}  // namespace

bool PhysicsForecasterOptions::IsValid(std::string* error) const {
  if (!(step_s > 0.0)) return invalid(error, "step_s must be > 0");
  if (!(disturbance_time_constant_s > 0.0)) {
    return invalid(error, "disturbance_time_constant_s must be > 0");
  }
  return true;
}

PhysicsForecaster::PhysicsForecaster(const protocol::Vessel& vessel,
                                     PhysicsForecasterOptions options)
    : options_(options),
      hull_(energy::HullModel::from(vessel.hull)),
      mass_inverse_(hull_.mass_matrix().inverse()),
      hotel_w_(vessel.hotel.mean_w),
      control_substeps_(std::max(1, static_cast<int>(std::lround(
                                        options.step_s * std::max(vessel.control.rate_hz, 1.0))))) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("physics forecaster: " + error);
}

PhysicsForecaster::PhysicsForecaster(const protocol::Vessel& vessel,
                                     std::shared_ptr<const forecast::ForecastModel> residual,
                                     PhysicsForecasterOptions options)
    : PhysicsForecaster(vessel, [&] {
        options.step_s = residual->step_s;
        return options;
      }()) {
  const int thrusters = static_cast<int>(vessel.thrusters.size());
  const forecast::Predictor& p = forecast::predictor_of(*residual, "power_residual",
                                                        forecast::power_residual_inputs(thrusters),
                                                        forecast::power_residual_outputs());
  name_ = residual->forecaster;
  residual_.emplace(Residual{residual, forecast::PredictorStepper(p), forecast::PredictorStepper(p),
                             Eigen::VectorXd::Zero(1 + thrusters)});
}

void PhysicsForecaster::reset() {
  if (residual_) {
    residual_->stepper.reset();
    residual_->last_w = 0.0;
  }
  last_.reset();
  disturbance_earth_.setZero();
  peak_thrust_power_w_ = 0.0;
}

double PhysicsForecaster::thrust_power_w(double curve_power_w) const {
  return forecast::held_thrust_power_w(curve_power_w, peak_thrust_power_w_);
}

bool PhysicsForecaster::delivered(const ForecastObservation& o) const {
  return o.duty.size() > 0 && delivered_power(o.power_w - hotel_w_, o.curve_power_w);
}

void PhysicsForecaster::observe(const ForecastObservation& now) {
  const double dt = options_.step_s;
  peak_thrust_power_w_ = std::max(peak_thrust_power_w_, now.power_w - hotel_w_);
  if (residual_) {
    // The step's inputs, now that its next duties are known (as the hybrid's power predictor).
    if (last_) {
      residual_->x(0) = residual_->last_w;
      set_duties(residual_->x, now.duty);
      residual_->stepper.step(residual_->x);
    }
    residual_->last_w = now.power_w - hotel_w_ - thrust_power_w(now.curve_power_w);
  }
  // Only where the thrusters delivered what was commanded does the commanded tau stand for the
  // real force: a command that moved (the thrusters' lag) or one the battery could not feed
  // (the ESCs' current limit) would read as a disturbance that is not there.
  if (last_ && delivered(*last_) && delivered(now) && now.duty.size() == last_->duty.size() &&
      (now.duty - last_->duty).cwiseAbs().maxCoeff() < kSteadyDutyChange) {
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
  // The pilot copy runs at the vehicle's control rate, as the vehicle's own does (its gains are
  // tuned for it); the forecast is reported at the forecaster's step.
  const int substeps = control_substeps_;
  const double dt = options_.step_s / substeps;
  energy::VesselState state{last_->eta, last_->nu};
  Eigen::Vector3d tau = last_->tau;
  double power = last_->power_w;
  double energy = 0.0;
  double residual_w = 0.0;
  if (residual_) {
    residual_->branch = residual_->stepper;
    residual_w = residual_->last_w;
  }
  for (int k = 1; k <= steps; ++k) {
    bool arrived = false;
    for (int sub = 0; sub < substeps && !arrived; ++sub) {
      const Eigen::Vector3d load = rotate(disturbance_earth_, -state.eta.z());
      state = energy::rk4_step(hull_, mass_inverse_, state, tau, load, 0.0, 0.0, dt);
      state.eta.z() = energy::wrap_angle(state.eta.z());
      const PilotStep step = pilot.step(state.eta, state.nu, dt);
      const double thrust_w = thrust_power_w(step.command.power_w);
      const double next_power = hotel_w_ + thrust_w + residual_w;
      energy += 0.5 * (power + next_power) * dt;
      power = next_power;
      // Held to the power limit, the thrust falls with it (a propeller's power goes as thrust
      // to the 3/2): the turn takes longer, as the vehicle's does.
      tau = step.command.tau_achieved;
      if (thrust_w < step.command.power_w)
        tau *= std::pow(thrust_w / step.command.power_w, 2.0 / 3.0);
      arrived = step.arrived;
      if (residual_ && (sub + 1 == substeps || arrived)) {
        // The residual over the next step, from this one's and the duties now commanded.
        residual_->x(0) = residual_w;
        set_duties(residual_->x, step.command.duty);
        residual_w = residual_->branch.step(residual_->x)(0);
      }
    }
    out.energy_j.push_back(energy);
    out.power_w.push_back(power);
    if (arrived) {
      out.arrival_step = k;
      break;
    }
  }
}

}  // namespace waverley::agent
