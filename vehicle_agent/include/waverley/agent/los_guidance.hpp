// Line-of-sight guidance (SPEC §5). Two laws toward the active waypoint p_k+1 (previous p_k):
//  - kPurePursuit (the paper): psi_d = atan2(y_d - y, x_d - x).
//  - kLookAhead (Fossen, Handbook ch. 12): path-tangential angle a_k of p_k -> p_k+1, cross-track
//    error e = -(x - x_k) sin a_k + (y - y_k) cos a_k (positive to the left of the path, ENU),
//    psi_d = a_k - atan(e / Delta), so that the vessel converges onto the straight path.
// Both share the paper's speed rule: u_d = 0 when D <= r_a or |psi_e| > gate (pi/5), else U,
// with psi_e = psi_d - psi wrapped to (-pi, pi] and D the distance to the waypoint.
// A waypoint is reached when D <= r_a (the radius of acceptance); guidance then moves to the next
// one and reports it, so that the caller (the supervisor) knows the task has been reached.
#pragma once

#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace waverley::agent {

enum class LosLaw { kPurePursuit, kLookAhead };

struct LosOptions {
  LosLaw law = LosLaw::kPurePursuit;
  double cruise_speed_mps = 0.7;                 // U (trial ASV)
  double acceptance_radius_m = 2.5;              // r_a (trial ASV)
  double heading_gate_rad = 0.6283185307179586;  // pi/5: surge set-point 0 beyond this
  double lookahead_m = 5.0;                      // Delta, kLookAhead only (Otter/MSS use 10 m)
  // kLookAhead only: also switch when the along-track distance passes the segment's end (a
  // vessel pushed off the path need not come back for the circle).
  bool switch_when_passed = true;

  bool IsValid(std::string* error) const;
  // U, r_a and the gate from the vessel's control settings; the other fields keep defaults.
  static LosOptions FromVessel(const protocol::Vessel& vessel);
};

struct LosOutput {
  double psi_d = 0.0;          // desired heading (rad)
  double psi_e = 0.0;          // wrapped psi_d - psi
  double u_d = 0.0;            // surge set-point (m/s)
  double u_e = 0.0;            // u_d - u
  double distance_m = 0.0;     // D to the active waypoint
  double cross_track_m = 0.0;  // e of the active segment (both laws report it)
  int waypoint = -1;           // index of the active waypoint after this step, -1 when finished
  bool reached = false;        // a waypoint was reached in this step (index `reached_waypoint`)
  int reached_waypoint = -1;
  bool finished = false;  // every waypoint reached: u_d = 0, psi_d = psi
};

class LosGuidance {
 public:
  explicit LosGuidance(LosOptions options = {});

  // A new path: from `start` (the first segment's p_k) through `waypoints` in order.
  void set_path(const Eigen::Vector2d& start, std::vector<Eigen::Vector2d> waypoints);
  // One waypoint at a time (the supervisor hands out the next task on arrival).
  void set_target(const Eigen::Vector2d& from, const Eigen::Vector2d& to);

  // One guidance step at position (x, y), heading psi, surge speed u.
  LosOutput update(const Eigen::Vector2d& position, double psi, double u);
  // Whether update() at this position would report a waypoint reached or the path finished
  // (changes nothing).
  bool reaches_at(const Eigen::Vector2d& position) const;

  int active_waypoint() const { return finished() ? -1 : active_; }
  // The active segment: from its start (the path's start, or the waypoint before) to the
  // active waypoint; once finished, the last segment.
  Eigen::Vector2d segment_start() const;
  Eigen::Vector2d segment_end() const;
  bool finished() const { return active_ >= static_cast<int>(waypoints_.size()); }
  const LosOptions& options() const { return options_; }

 private:
  // The active waypoint once every waypoint reached from `position` is switched past.
  int active_after(const Eigen::Vector2d& position) const;

  LosOptions options_;
  Eigen::Vector2d start_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> waypoints_;
  int active_ = 0;
};

}  // namespace waverley::agent
