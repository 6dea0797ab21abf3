// The plan as the vehicle holds it: the server's plan document for one vehicle (GET
// .../vehicles/{vehicle}/plan, or a replan answer) read into what guidance and the supervisor
// need. Positions are local metres about the mission home, as the agent navigates.
#pragma once

#include "waverley/agent/supervisor.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace waverley::agent {

struct OnboardTask {
  std::string id;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double reward = 0.0;
  bool hold = false;  // a station-keeping task: hold position for hold_s on arrival
  double hold_s = 0.0;
};

struct OnboardLeg {
  double mean_j = 0.0;
  double std_j = 0.0;
};

struct OnboardPlan {
  std::string mission;
  int plan_version = 0;  // what a replan request names
  std::string vehicle;
  std::vector<OnboardTask> tasks;  // visiting order, home excluded
  std::vector<OnboardLeg> legs;    // start -> tasks... -> home: tasks.size() + 1 legs
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d home_m = Eigen::Vector2d::Zero();
  protocol::LatLon home_geo;    // the mission home: origin of the local frame
  double energy_mean_j = 0.0;   // mu_Hp
  double energy_std_j = 0.0;    // sigma_Hp
  double replan_basis_j = 0.0;  // what energy_consumed_j is measured against
  double budget_j = 0.0;        // the energy the route was planned against, from its start
  double battery_capacity_j = 0.0;
  double battery_capacity_std_j = 0.0;
  double limit_voltage_v = 0.0;
  double state_of_charge = 1.0;  // at launch
  protocol::SupervisorChecks checks = protocol::SupervisorChecks::kBelief;
  double delta_b = -1.0, delta_p = -1.0, delta_t = -1.0, delta_r = -1.0;
  protocol::RouteWorlds worlds;  // flight mode: the route's worlds, for the belief
  bool return_home = false;      // a replan found no task affordable: the route is home only
  // The speed set-point the plan was flown at by the planner (the mission may override the
  // vessel's); 0: the vessel's own.
  double cruise_speed_mps = 0.0;
  double reward() const;
};

// Reads {"mission", "plan_version", "vehicle": {...}}. Throws waverley::Error (kInvalidField)
// naming the field when the document is not a plan.
OnboardPlan parse_onboard_plan(const nlohmann::json& document);

// The pose a vehicle is launched in for this plan: at its start, facing the first task (home when
// there is none), [x, y, psi].
Eigen::Vector3d launch_pose(const OnboardPlan& plan);

// The supervisor's view of the plan: each task's leg is the leg into it; battery H_b.
SupervisorPlan to_supervisor_plan(const OnboardPlan& plan);
// The vessel as the plan flies it: its cruise speed set to the plan's (when the plan sets one).
protocol::Vessel at_plan_speed(protocol::Vessel vessel, const OnboardPlan& plan);

}  // namespace waverley::agent
