// Dynamic positioning (SPEC §5): the inertial position error rotated into the body frame,
//   [x_b, y_b] = R(psi)^T [x_d - x, y_d - y],  psi_b = wrap(psi_d - psi),
// and tau_X = PID(x_b), tau_Y = PID(y_b), tau_N = PID(psi_b). The derivative terms act on the
// measured body velocities (d x_b/dt ~ -u, d y_b/dt ~ -v, d psi_b/dt = -r for a fixed pose).
#pragma once

#include "waverley/agent/pid.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <string>

namespace waverley::agent {

struct DpOptions {
  PidOptions surge;  // x_b (m) -> X (N)
  PidOptions sway;   // y_b (m) -> Y (N)
  PidOptions yaw;    // psi_b (rad) -> N (N·m), angle_error forced on

  bool IsValid(std::string* error) const;
  // The vessel's control.dp_surge, dp_sway and dp_yaw gains.
  static DpOptions FromVessel(const protocol::Vessel& vessel);
};

// The body-frame pose error [x_b, y_b, psi_b] of pose eta = [x, y, psi] to eta_d.
Eigen::Vector3d body_frame_error(const Eigen::Vector3d& eta_d, const Eigen::Vector3d& eta);

class DpController {
 public:
  explicit DpController(DpOptions options = {});
  // eta = [x, y, psi], nu = [u, v, r].
  Eigen::Vector3d update(const Eigen::Vector3d& eta_d, const Eigen::Vector3d& eta,
                         const Eigen::Vector3d& nu, double dt);
  void reset();
  const Pid& surge() const { return surge_; }
  const Pid& sway() const { return sway_; }
  const Pid& yaw() const { return yaw_; }

 private:
  Pid surge_, sway_, yaw_;
};

}  // namespace waverley::agent
