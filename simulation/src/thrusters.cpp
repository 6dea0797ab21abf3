#include "waverley/simulation/thrusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "waverley/energy_model/power_curve.hpp"

namespace waverley::simulation {

ThrusterBank::ThrusterBank(const protocol::Vessel& vessel, double step_s)
    : thrusters_(vessel.thrusters),
      t_autopilot_(energy::ThrusterSet(vessel, energy::AllocationMode::kAutopilot).configuration()),
      t_dp_(energy::ThrusterSet(vessel, energy::AllocationMode::kDynamicPositioning)
                .configuration()) {
  const int n = size();
  decay_.setZero(n);
  mean_gain_.setZero(n);
  commanded_.setZero(n);
  thrust_.setZero(n);
  mean_.setZero(n);
  for (int i = 0; i < n; ++i) {
    const double tau = thrusters_[static_cast<std::size_t>(i)].time_constant_s;
    if (tau > 0.0) {
      // f(t) = fc + (f0 - fc) e^(-t/tau): exact at the step's end and in its mean.
      decay_(i) = std::exp(-step_s / tau);
      mean_gain_(i) = tau / step_s * (1.0 - decay_(i));
    }
  }
}

void ThrusterBank::command(energy::AllocationMode mode, std::span<const double> duty) {
  if (off_) return;
  const int n = size();
  if (!duty.empty() && static_cast<int>(duty.size()) != n) {
    throw std::invalid_argument("ThrusterBank: " + std::to_string(duty.size()) + " duties for " +
                                std::to_string(n) + " thrusters");
  }
  for (double d : duty) {
    if (!std::isfinite(d)) throw std::invalid_argument("ThrusterBank: non-finite duty");
  }
  mode_ = mode;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    commanded_(i) = duty.empty() ? 0.0 : thrust_from_duty(thrusters_[k], duty[k]);
  }
}

void ThrusterBank::power_off() {
  // The ESCs cut the motors: no spin-down thrust worth modelling.
  off_ = true;
  commanded_.setZero();
  thrust_.setZero();
  mean_.setZero();
  curve_power_w_ = 0.0;
}

void ThrusterBank::step() {
  for (int i = 0; i < size(); ++i) {
    const double delta = thrust_(i) - commanded_(i);
    mean_(i) = commanded_(i) + delta * mean_gain_(i);
    thrust_(i) = commanded_(i) + delta * decay_(i);
  }
  curve_power_w_ = curve_power(mean_);
}

double ThrusterBank::curve_power(const energy::QpVector& thrust) const {
  double sum = 0.0;
  for (int i = 0; i < size(); ++i) {
    sum += energy::thruster_power_w(thrusters_[static_cast<std::size_t>(i)].power, thrust(i));
  }
  return sum;
}

Eigen::Vector3d ThrusterBank::body_force() const {
  return (mode_ == energy::AllocationMode::kAutopilot ? t_autopilot_ : t_dp_) * mean_;
}

double ThrusterBank::electrical_power_w(double power_scale) const {
  return curve_power_w_ * power_scale;
}

double ThrusterBank::limit_power(double max_w, double power_scale) {
  const double full_power = electrical_power_w(power_scale);
  if (full_power <= max_w) return 1.0;
  const energy::QpVector full = mean_;
  auto fits = [&](double factor) { return curve_power(factor * full) * power_scale <= max_w; };
  // Each curve is k |f|^e (0 in its dead band), so for a factor s < 1 the power is at most
  // s^e_min times the full power: s = (max / P)^(1 / e_min) always fits, and is exact when the
  // exponents agree (the presets). A few relative nudges absorb the curves' single-precision
  // rounding; bisection below that guess is the fallback. This runs only while limited.
  double e_min = 0.0;
  for (int i = 0; i < size(); ++i) {
    const double e = thrusters_[static_cast<std::size_t>(i)].power.exponent;
    if (full(i) != 0.0 && (e_min == 0.0 || e < e_min)) e_min = e;
  }
  double factor = 0.0;
  if (max_w > 0.0 && e_min > 0.0) {
    factor = std::pow(max_w / full_power, 1.0 / e_min);
    for (int k = 0; k < 8 && !fits(factor); ++k) factor *= 1.0 - 1e-6;
    if (!fits(factor)) {
      double lo = 0.0, hi = factor;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (fits(mid) ? lo : hi) = mid;
      }
      factor = lo;
    }
  }
  mean_ = factor * full;
  thrust_ *= factor;
  curve_power_w_ = curve_power(mean_);
  return factor;
}

}  // namespace waverley::simulation
