#include "waverley/agent/autopilot.hpp"

namespace waverley::agent {

bool AutopilotOptions::IsValid(std::string* error) const {
  std::string why;
  if (!surge.IsValid(&why)) {
    if (error != nullptr) *error = "surge: " + why;
    return false;
  }
  if (!yaw.IsValid(&why)) {
    if (error != nullptr) *error = "yaw: " + why;
    return false;
  }
  return true;
}

AutopilotOptions AutopilotOptions::FromVessel(const protocol::Vessel& vessel) {
  AutopilotOptions o;
  o.surge = PidOptions::FromGains(vessel.control.surge);
  o.yaw = PidOptions::FromGains(vessel.control.yaw, true);
  return o;
}

Autopilot::Autopilot(AutopilotOptions options)
    : surge_(options.surge), yaw_(options.yaw.with_angle_error()) {}

Eigen::Vector3d Autopilot::update(double u_d, double u, double psi_d, double psi, double r,
                                  double dt) {
  const double x = surge_.update(u_d, u, dt);
  const double n = yaw_.update(psi_d, psi, dt, r);
  return {x, 0.0, n};
}

void Autopilot::reset() {
  surge_.reset();
  yaw_.reset();
}

}  // namespace waverley::agent
