// Transit autopilot (SPEC §5): tau_X = PID(u_e), tau_Y = 0 (sway is not regulated, as on the
// trial vehicle), tau_N = PID(psi_e) with the error wrapped and the gyro's r as the derivative.
#pragma once

#include "waverley/agent/pid.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <string>

namespace waverley::agent {

struct AutopilotOptions {
  PidOptions surge;  // on u (m/s) -> X (N)
  PidOptions yaw;    // on psi (rad) -> N (N·m), angle_error forced on

  bool IsValid(std::string* error) const;
  // The vessel's control.surge and control.yaw gains (trial ASV: 50/5/20 |40 N|, 50/10/30 |40
  // N·m|).
  static AutopilotOptions FromVessel(const protocol::Vessel& vessel);
};

class Autopilot {
 public:
  explicit Autopilot(AutopilotOptions options = {});
  // tau = [X, Y, N] for surge set-point u_d and heading set-point psi_d, at measured u, psi, r.
  Eigen::Vector3d update(double u_d, double u, double psi_d, double psi, double r, double dt);
  void reset();
  const Pid& surge() const { return surge_; }
  const Pid& yaw() const { return yaw_; }

 private:
  Pid surge_, yaw_;
};

}  // namespace waverley::agent
