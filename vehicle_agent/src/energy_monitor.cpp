#include "waverley/agent/energy_monitor.hpp"

#include <cmath>

namespace waverley::agent {

bool EnergyMonitorOptions::IsValid(std::string* error) const {
  if (!(max_gap_s > 0.0)) {
    if (error != nullptr) *error = "max_gap_s must be > 0";
    return false;
  }
  if (!(std::isfinite(voltage_time_constant_s) && voltage_time_constant_s >= 0.0)) {
    if (error != nullptr) *error = "voltage_time_constant_s must be >= 0";
    return false;
  }
  return true;
}

EnergyMonitor::EnergyMonitor(EnergyMonitorOptions options) : options_(options) {}

bool EnergyMonitor::add_sample(double t_s, double voltage_v, double current_a) {
  if (!std::isfinite(t_s) || !std::isfinite(voltage_v) || !std::isfinite(current_a)) return false;
  if (samples_ > 0 && !(t_s > t_)) return false;
  const double p = voltage_v * current_a;
  if (samples_ > 0) {
    const double dt = t_s - t_;
    if (dt > options_.max_gap_s) ++gaps_;
    e_m_ += 0.5 * (p + power_) * dt;
    // Exact first-order step for samples dt apart.
    const double tau = options_.voltage_time_constant_s;
    const double keep = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
    filtered_voltage_ = keep * filtered_voltage_ + (1.0 - keep) * voltage_v;
  } else {
    filtered_voltage_ = voltage_v;
  }
  t_ = t_s;
  voltage_ = voltage_v;
  power_ = p;
  ++samples_;
  return true;
}

}  // namespace waverley::agent
