#include "waverley/agent/learned_forecaster.hpp"

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/error.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

const forecast::Predictor& role(const forecast::ForecastModel& model, const std::string& name,
                                const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs) {
  const auto it = model.predictors.find(name);
  if (it == model.predictors.end()) {
    throw Error(ErrorCode::kInvalidField, "the model has no " + name + " predictor",
                "/predictors/" + name);
  }
  if (it->second.inputs != inputs || it->second.outputs != outputs) {
    throw Error(ErrorCode::kInvalidField,
                "the " + name +
                    " predictor's features are not this forecaster's (another "
                    "vessel's thrusters, or another model's roles)",
                "/predictors/" + name + "/inputs");
  }
  return it->second.predictor;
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
      motion_(role(model, "motion", forecast::motion_inputs(), forecast::motion_outputs())),
      power_(role(model, "power", forecast::power_inputs(thrusters), forecast::power_outputs())),
      motion_branch_(motion_),
      power_branch_(power_),
      motion_x_(8),
      power_x_(1 + thrusters) {}

void LearnedForecaster::reset() {
  motion_.reset();
  power_.reset();
  last_.reset();
}

void LearnedForecaster::motion_input(const Eigen::Vector3d& nu, double psi,
                                     const Eigen::Vector3d& tau) {
  motion_x_.head<3>() = nu;
  motion_x_(3) = std::sin(psi);
  motion_x_(4) = std::cos(psi);
  motion_x_.tail<3>() = tau;
}

void LearnedForecaster::power_input(double power_w, const Eigen::VectorXd& next_duty) {
  power_x_(0) = power_w;
  for (Eigen::Index i = 0; i + 1 < power_x_.size(); ++i) {
    power_x_(i + 1) = i < next_duty.size() ? next_duty(i) : 0.0;
  }
}

void LearnedForecaster::observe(const ForecastObservation& now) {
  if (last_) {
    motion_input(last_->nu, last_->eta.z(), last_->tau);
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
  double power = last_->power_w;
  double energy = 0.0;
  for (int k = 1; k <= steps; ++k) {
    motion_input(nu, eta.z(), tau);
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
