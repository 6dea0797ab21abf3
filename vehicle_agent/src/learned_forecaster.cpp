#include "waverley/agent/learned_forecaster.hpp"

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/error.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

// Whether the model's motion predictor is the one with wind inputs.
bool takes_wind(const forecast::ForecastModel& model) {
  const auto it = model.predictors.find("motion");
  return it != model.predictors.end() && it->second.inputs == forecast::motion_inputs(true);
}

Eigen::Vector2d wind_or_calm(const std::optional<Eigen::Vector2d>& wind) {
  return wind ? *wind : Eigen::Vector2d::Zero();
}

}  // namespace

LearnedForecaster::LearnedForecaster(const forecast::ForecastModel& model, int thrusters)
    : LearnedForecaster(model, thrusters, nullptr) {}

LearnedForecaster::LearnedForecaster(std::shared_ptr<const forecast::ForecastModel> model,
                                     int thrusters)
    : LearnedForecaster(*model, thrusters, model) {}

LearnedForecaster::LearnedForecaster(const forecast::ForecastModel& model, int thrusters,
                                     std::shared_ptr<const forecast::ForecastModel> owned)
    : owned_(std::move(owned)),
      name_(model.forecaster),
      step_s_(model.step_s),
      wind_(takes_wind(model)),
      motion_(forecast::predictor_of(model, "motion", forecast::motion_inputs(wind_),
                                     forecast::motion_outputs())),
      power_(forecast::predictor_of(model, "power", forecast::power_inputs(thrusters),
                                    forecast::power_outputs())),
      motion_branch_(motion_),
      power_branch_(power_),
      motion_x_(wind_ ? 10 : 8),
      power_x_(1 + thrusters) {}

void LearnedForecaster::reset() {
  motion_.reset();
  power_.reset();
  last_.reset();
}

void LearnedForecaster::motion_input(const Eigen::Vector3d& nu, double psi,
                                     const Eigen::Vector3d& tau, const Eigen::Vector2d& wind) {
  const double c = std::cos(psi), s = std::sin(psi);
  motion_x_.head<3>() = nu;
  motion_x_(3) = s;
  motion_x_(4) = c;
  motion_x_.segment<3>(5) = tau;
  if (wind_) motion_x_.segment<2>(8) = forecast::body_from_earth(wind, psi);
}

void LearnedForecaster::power_input(double power_w, const Eigen::VectorXd& next_duty) {
  power_x_(0) = power_w;
  for (Eigen::Index i = 0; i + 1 < power_x_.size(); ++i) {
    power_x_(i + 1) = i < next_duty.size() ? next_duty(i) : 0.0;
  }
}

void LearnedForecaster::observe(const ForecastObservation& now) {
  if (last_) {
    motion_input(last_->nu, last_->eta.z(), last_->tau, wind_or_calm(last_->wind));
    motion_.step(motion_x_);
    power_input(last_->power_w, now.duty);
    power_.step(power_x_);
  }
  last_ = now;
}

void LearnedForecaster::forecast(Pilot pilot, int steps, EnergyForecast& out) {
  out.step_s = step_s_;
  out.arrival_step = -1;
  out.energy_j.clear();
  out.power_w.clear();
  if (!last_) return;
  motion_branch_ = motion_;
  power_branch_ = power_;
  const double dt = step_s_;
  Eigen::Vector3d eta = last_->eta, nu = last_->nu, tau = last_->tau;
  const Eigen::Vector2d wind = wind_or_calm(last_->wind);
  double power = last_->power_w;
  double energy = 0.0;
  for (int k = 1; k <= steps; ++k) {
    motion_input(nu, eta.z(), tau, wind);
    nu = motion_branch_.step(motion_x_);
    const double c = std::cos(eta.z()), s = std::sin(eta.z());
    eta += dt * Eigen::Vector3d(c * nu.x() - s * nu.y(), s * nu.x() + c * nu.y(), nu.z());
    eta.z() = energy::wrap_angle(eta.z());
    const PilotStep step = pilot.step(eta, nu, dt);
    power_input(power, Eigen::Map<const Eigen::VectorXd>(step.command.duty.data(),
                                                         step.command.duty.size()));
    const double next_power = power_branch_.step(power_x_)(0);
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
