#include "waverley/agent/dp_controller.hpp"

#include "waverley/agent/angles.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

bool check(const PidOptions& o, const char* name, std::string* error) {
  std::string why;
  if (o.IsValid(&why)) return true;
  if (error != nullptr) *error = std::string(name) + ": " + why;
  return false;
}

}  // namespace

bool DpOptions::IsValid(std::string* error) const {
  return check(surge, "surge", error) && check(sway, "sway", error) && check(yaw, "yaw", error);
}

DpOptions DpOptions::FromVessel(const protocol::Vessel& vessel) {
  DpOptions o;
  o.surge = PidOptions::FromGains(vessel.control.dp_surge);
  o.sway = PidOptions::FromGains(vessel.control.dp_sway);
  o.yaw = PidOptions::FromGains(vessel.control.dp_yaw, true);
  return o;
}

Eigen::Vector3d body_frame_error(const Eigen::Vector3d& eta_d, const Eigen::Vector3d& eta) {
  const double dx = eta_d.x() - eta.x();
  const double dy = eta_d.y() - eta.y();
  const double c = std::cos(eta.z());
  const double s = std::sin(eta.z());
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(eta_d.z() - eta.z())};
}

DpController::DpController(DpOptions options)
    : surge_(options.surge), sway_(options.sway), yaw_(options.yaw.with_angle_error()) {}

Eigen::Vector3d DpController::update(const Eigen::Vector3d& eta_d, const Eigen::Vector3d& eta,
                                     const Eigen::Vector3d& nu, double dt) {
  const Eigen::Vector3d e = body_frame_error(eta_d, eta);
  return {surge_.update_error(e.x(), nu.x(), dt), sway_.update_error(e.y(), nu.y(), dt),
          yaw_.update_error(e.z(), nu.z(), dt)};
}

void DpController::reset() {
  surge_.reset();
  sway_.reset();
  yaw_.reset();
}

}  // namespace waverley::agent
