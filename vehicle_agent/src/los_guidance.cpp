#include "waverley/agent/los_guidance.hpp"

#include "waverley/agent/angles.hpp"
#include "waverley/protocol/invalid.hpp"

#include <cmath>
#include <utility>

namespace waverley::agent {
bool LosOptions::IsValid(std::string* error) const {
  if (!(cruise_speed_mps >= 0.0 && std::isfinite(cruise_speed_mps))) {
    return invalid(error, "cruise_speed_mps must be finite and >= 0");
  }
  if (!(acceptance_radius_m > 0.0 && std::isfinite(acceptance_radius_m))) {
    return invalid(error, "acceptance_radius_m must be finite and > 0");
  }
  if (!(heading_gate_rad > 0.0 && heading_gate_rad <= kPi)) {
    return invalid(error, "heading_gate_rad must be in (0, pi]");
  }
  if (law == LosLaw::kLookAhead && !(lookahead_m > 0.0 && std::isfinite(lookahead_m))) {
    return invalid(error, "lookahead_m must be finite and > 0");
  }
  return true;
}

LosOptions LosOptions::FromVessel(const protocol::Vessel& vessel) {
  LosOptions o;
  const protocol::Control& c = vessel.control;
  if (c.cruise_speed_mps > 0.0) o.cruise_speed_mps = c.cruise_speed_mps;
  if (c.arrival_radius_m > 0.0) o.acceptance_radius_m = c.arrival_radius_m;
  if (c.los_heading_gate_rad > 0.0) o.heading_gate_rad = c.los_heading_gate_rad;
  return o;
}

LosGuidance::LosGuidance(LosOptions options) : options_(options) {}

void LosGuidance::set_path(const Eigen::Vector2d& start, std::vector<Eigen::Vector2d> waypoints) {
  start_ = start;
  waypoints_ = std::move(waypoints);
  active_ = 0;
}

void LosGuidance::set_target(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  set_path(from, {to});
}

int LosGuidance::active_after(const Eigen::Vector2d& position) const {
  const int n = static_cast<int>(waypoints_.size());
  int active = active_;
  // Switch past every waypoint already inside its circle (or passed, for look-ahead).
  while (active < n) {
    const Eigen::Vector2d& target = waypoints_[active];
    const Eigen::Vector2d& from = active == 0 ? start_ : waypoints_[active - 1];
    bool reached = (target - position).norm() <= options_.acceptance_radius_m;
    if (!reached && options_.law == LosLaw::kLookAhead && options_.switch_when_passed) {
      const Eigen::Vector2d segment = target - from;
      const double length = segment.norm();
      if (length > 0.0) reached = (position - from).dot(segment) / length >= length;
    }
    if (!reached) break;
    ++active;
  }
  return active;
}

bool LosGuidance::reaches_at(const Eigen::Vector2d& position) const {
  const int next = active_after(position);
  return next > active_ || next >= static_cast<int>(waypoints_.size());
}

LosOutput LosGuidance::update(const Eigen::Vector2d& position, double psi, double u) {
  LosOutput out;
  const int n = static_cast<int>(waypoints_.size());
  const int next = active_after(position);
  if (next > active_) {
    out.reached = true;
    out.reached_waypoint = next - 1;
  }
  active_ = next;
  if (active_ >= n) {
    out.finished = true;
    out.psi_d = wrap_angle(psi);
    out.u_d = 0.0;
    out.u_e = -u;
    return out;
  }

  const Eigen::Vector2d& target = waypoints_[active_];
  const Eigen::Vector2d& from = active_ == 0 ? start_ : waypoints_[active_ - 1];
  const Eigen::Vector2d to_target = target - position;
  out.waypoint = active_;
  out.distance_m = to_target.norm();

  const Eigen::Vector2d segment = target - from;
  const double alpha = segment.norm() > 0.0 ? std::atan2(segment.y(), segment.x())
                                            : std::atan2(to_target.y(), to_target.x());
  const Eigen::Vector2d rel = position - from;
  out.cross_track_m = -rel.x() * std::sin(alpha) + rel.y() * std::cos(alpha);

  if (options_.law == LosLaw::kPurePursuit || segment.norm() == 0.0) {
    out.psi_d = std::atan2(to_target.y(), to_target.x());
  } else {
    out.psi_d = wrap_angle(alpha - std::atan(out.cross_track_m / options_.lookahead_m));
  }
  out.psi_e = wrap_angle(out.psi_d - psi);
  const bool gate = std::abs(out.psi_e) > options_.heading_gate_rad;
  out.u_d =
      (out.distance_m <= options_.acceptance_radius_m || gate) ? 0.0 : options_.cruise_speed_mps;
  out.u_e = out.u_d - u;
  return out;
}

Eigen::Vector2d LosGuidance::segment_start() const {
  const int end = std::min<int>(active_, static_cast<int>(waypoints_.size()) - 1);
  return end <= 0 ? start_ : waypoints_[static_cast<std::size_t>(end - 1)];
}

Eigen::Vector2d LosGuidance::segment_end() const {
  if (waypoints_.empty()) return start_;
  const int end = std::min<int>(active_, static_cast<int>(waypoints_.size()) - 1);
  return waypoints_[static_cast<std::size_t>(end)];
}

}  // namespace waverley::agent
