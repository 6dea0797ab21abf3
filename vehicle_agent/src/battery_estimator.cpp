#include "waverley/agent/battery_estimator.hpp"

#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waverley::agent {

bool BatteryEstimatorOptions::IsValid(std::string* error) const {
  const std::pair<const char*, double> positive[] = {
      {"initial_soc_std", initial_soc_std},
      {"initial_resistance_std_ohm", initial_resistance_std_ohm},
      {"voltage_std_v", voltage_std_v}};
  for (const auto& [name, value] : positive) {
    if (!(std::isfinite(value) && value > 0.0)) {
      return invalid(error, std::string(name) + " must be finite and > 0");
    }
  }
  if (!(std::isfinite(resistance_walk_ohm_per_sqrt_s) && resistance_walk_ohm_per_sqrt_s >= 0.0)) {
    return invalid(error, "resistance_walk_ohm_per_sqrt_s must be finite and >= 0");
  }
  if (!(std::isfinite(min_current_a) && min_current_a >= 0.0)) {
    return invalid(error, "min_current_a must be finite and >= 0");
  }
  if (!(std::isfinite(update_period_s) && update_period_s >= 0.0)) {
    return invalid(error, "update_period_s must be finite and >= 0");
  }
  return true;
}

BatteryEstimator::BatteryEstimator(const energy::BatteryModel& model, double state_of_charge,
                                   BatteryEstimatorOptions options)
    : model_(model), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("battery estimator: " + why);
  if (!model_.IsValid(&why)) throw std::invalid_argument("battery estimator: " + why);
  if (!(state_of_charge > 0.0 && state_of_charge <= 1.0)) {
    throw std::invalid_argument("battery estimator: state_of_charge must be in (0, 1]");
  }
  x_ << state_of_charge, model_.internal_resistance_ohm;
  p_.setZero();
  p_(0, 0) = options_.initial_soc_std * options_.initial_soc_std;
  p_(1, 1) = options_.initial_resistance_std_ohm * options_.initial_resistance_std_ohm;
  voc_ = model_.open_circuit_voltage_v(state_of_charge);
}

void BatteryEstimator::add_sample(double t_s, double voltage_v, double current_a) {
  if (!(std::isfinite(t_s) && std::isfinite(voltage_v) && std::isfinite(current_a))) return;
  if (started_ && !(t_s > t_)) return;
  const double power_w = voltage_v * current_a;
  if (started_) {
    // Predict: the energy since the last sample (trapezoid, as the energy monitor counts it).
    const double dt = t_s - t_;
    const double energy_j = 0.5 * (power_w + last_power_w_) * dt;
    x_(0) -= energy_j / model_.capacity_j;
    const double walk = options_.resistance_walk_ohm_per_sqrt_s;
    p_(1, 1) += walk * walk * dt;
    // The capacity's uncertainty grows the charge's with the energy counted.
    const double capacity_rel = model_.capacity_std_j / model_.capacity_j;
    const double q = capacity_rel * energy_j / model_.capacity_j;
    p_(0, 0) += q * q;
  }
  started_ = true;
  t_ = t_s;
  last_power_w_ = power_w;
  voc_ = voltage_v + current_a * x_(1);
  if (current_a < options_.min_current_a || t_s < next_update_s_) return;
  next_update_s_ = t_s + options_.update_period_s;
  // Update on V_m = V_oc(soc) - I R.
  const double soc = std::clamp(x_(0), 0.0, 1.0);
  const Eigen::RowVector2d h(model_.slope_v(soc), -current_a);
  const double predicted = model_.open_circuit_voltage_v(soc) - current_a * x_(1);
  const double s = h * p_ * h.transpose() + options_.voltage_std_v * options_.voltage_std_v;
  const Eigen::Vector2d k = p_ * h.transpose() / s;
  x_ += k * (voltage_v - predicted);
  // Joseph form, for a covariance that stays symmetric positive semi-definite.
  const Eigen::Matrix2d a = Eigen::Matrix2d::Identity() - k * h;
  p_ = a * p_ * a.transpose() + k * k.transpose() * options_.voltage_std_v * options_.voltage_std_v;
  x_(0) = std::clamp(x_(0), 0.0, 1.0);
  x_(1) = std::max(x_(1), 0.0);
}

double BatteryEstimator::state_of_charge_std() const { return std::sqrt(std::max(0.0, p_(0, 0))); }

double BatteryEstimator::resistance_std_ohm() const { return std::sqrt(std::max(0.0, p_(1, 1))); }

double BatteryEstimator::usable_energy_j(double load_w) const {
  energy::BatteryModel m = model_;
  m.internal_resistance_ohm = x_(1);
  return m.usable_energy_j(x_(0), load_w);
}

double BatteryEstimator::usable_energy_std_j(double load_w) const {
  energy::BatteryModel m = model_;
  m.internal_resistance_ohm = x_(1);
  const double left = m.usable_energy_j(x_(0), load_w);
  const double capacity = left / model_.capacity_j * model_.capacity_std_j;
  return std::hypot(state_of_charge_std() * model_.capacity_j, capacity);
}

}  // namespace waverley::agent
