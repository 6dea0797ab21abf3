// Reference trajectories for one leg between two tasks, and for station keeping at a task. A
// trajectory is a list of reference states sampled at a fixed step; consecutive samples with the
// same state are merged into one with their summed duration, which is exact (the power is a
// function of the reference state and the scenario only) and makes a long straight cruise cost one
// evaluation.
#pragma once

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <string>
#include <vector>

namespace waverley::energy {

struct ReferenceState {
  Vector3 nu = Vector3::Zero();      // u, v, r over ground, body frame
  Vector3 nu_dot = Vector3::Zero();  // body-frame accelerations
  double psi = 0.0;                  // heading (rad, from east, CCW)
  double duration_s = 0.0;           // how long this state lasts
  AllocationMode mode = AllocationMode::kAutopilot;
};

struct Trajectory {
  std::vector<ReferenceState> states;
  double length_m = 0.0;    // distance travelled over ground
  double duration_s = 0.0;  // total time
  int steps = 0;            // time steps before merging
};

struct TrajectoryOptions {
  protocol::TrajectoryMode mode = protocol::TrajectoryMode::kPaper;
  double speed_mps = 0.7;           // cruise set-point U
  double time_step_s = 0.1;         // realistic mode: 10 Hz
  double max_accel_mps2 = 0.2;      // realistic: surge acceleration and deceleration limit
  double max_yaw_rate_rps = 0.5;    // realistic: turn-rate limit
  double max_yaw_accel_rps2 = 0.5;  // realistic: yaw acceleration limit
  double arrival_radius_m = 2.5;    // realistic: the leg ends on entering this radius
  double expected_turn_rad = 1.5707963267948966;  // realistic: heading change at leg start

  // The planner's mode, except flight mode, whose base is paper legs (flight_model/).
  static TrajectoryOptions from(const protocol::Vessel& vessel, double speed_mps,
                                const protocol::PlannerOptions& planner);
  bool IsValid(std::string* error) const;
};

// Paper mode: straight line at constant U with an instant heading change (one state).
// Realistic mode: turn in place through expected_turn_rad with a trapezoidal yaw-rate profile
// (the LOS guidance holds surge at 0 while the heading error exceeds pi/5), accelerate from rest,
// cruise, and decelerate to rest on reaching the radius of acceptance.
Trajectory leg_trajectory(protocol::LocalPoint from, protocol::LocalPoint to,
                          const TrajectoryOptions& options);

// Station keeping for `duration_s` at heading psi (dynamic-positioning configuration, at rest).
Trajectory hold_trajectory(double psi, double duration_s);

}  // namespace waverley::energy
