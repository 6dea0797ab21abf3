#include "log_forces.hpp"

#include "waverley/energy_model/power_curve.hpp"
#include "waverley/energy_model/thruster_set.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::energy::identification {

LogForces reconstruct_forces(const VehicleLog& log, const protocol::Vessel& vessel,
                             double max_gap_s) {
  const ThrusterSet autopilot(vessel, AllocationMode::kAutopilot);
  const ThrusterSet dp(vessel, AllocationMode::kDynamicPositioning);
  const std::size_t n = vessel.thrusters.size();
  const std::size_t rows = log.rows();
  LogForces out;
  out.tau.assign(rows, Eigen::Vector3d::Zero());
  out.propulsion_w.assign(rows, 0.0);
  out.segment_start.assign(rows, false);
  // Thrust at t_k, per thruster: starts at rest (the agent logs from before the first command).
  Eigen::VectorXd thrust = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  Eigen::VectorXd mean(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < rows; ++k) {
    out.segment_start[k] = k == 0 || log.t_s[k] - log.t_s[k - 1] > max_gap_s;
    double power = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      power += thruster_power_w(vessel.thrusters[i].power, thrust(static_cast<Eigen::Index>(i)));
    }
    out.propulsion_w[k] = power;
    if (k + 1 == rows) break;
    const double dt = log.t_s[k + 1] - log.t_s[k];
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double commanded = thrust_from_duty(vessel.thrusters[i], log.duty[k][i]);
      const double time_constant = vessel.thrusters[i].time_constant_s;
      // f(t) = c + (f0 - c) e^(-t/T): exact at the interval's end and in its mean for a command
      // held over the interval (as ThrusterBank does on its finer step).
      double decay = 0.0, mean_gain = 0.0;
      if (time_constant > 0.0 && dt > 0.0) {
        decay = std::exp(-dt / time_constant);
        mean_gain = time_constant / dt * (1.0 - decay);
      }
      mean(ii) = commanded + (thrust(ii) - commanded) * mean_gain;
      thrust(ii) = commanded + (thrust(ii) - commanded) * decay;
    }
    const ThrusterSet& set = log.mode[k] == AllocationMode::kAutopilot ? autopilot : dp;
    out.tau[k] = set.configuration() * mean;
  }

  double settle_s = 0.0;
  for (const protocol::Thruster& t : vessel.thrusters) {
    settle_s = std::max(settle_s, 5.0 * t.time_constant_s);
  }
  const double floor_v = vessel.battery.warn_voltage_v + 0.05;
  out.usable.assign(rows, true);
  for (std::size_t k = 0; k < rows; ++k) {
    if (!(log.voltage_v[k] <= floor_v)) continue;  // NaN (no sample) is not limited
    for (std::size_t j = k; j-- > 0 && log.t_s[j] >= log.t_s[k] - 0.15;) out.usable[j] = false;
    for (std::size_t j = k; j < rows && log.t_s[j] <= log.t_s[k] + settle_s + 0.1; ++j) {
      out.usable[j] = false;
    }
  }
  return out;
}

}  // namespace waverley::energy::identification
