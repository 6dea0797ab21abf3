// One builder of a vehicle's plan from its route in a group's nodes, for planning and replanning
// alike: legs, tasks, totals, both risk figures and the supervisor's settings. Private to
// planner/src.
#pragma once

#include "waverley/energy_model/leg_row.hpp"
#include "waverley/planner/replan.hpp"

#include <string>
#include <vector>

namespace waverley::planner::detail {

// Where a route's legs come from: the group's matrix, and for a replan the legs from the
// vehicle's location (node solver::ReplanProblem::kLocation) simulated for it.
struct RouteLegs {
  const GroupState& group;
  const energy::LegRow* location_row = nullptr;

  double mean(int a, int b) const;
  double stddev(int a, int b) const;
  const float* samples(int a, int b) const;
  std::string node_id(int node) const;  // "location" for kLocation
};

// What a replan's energy left is measured from: the paper's mu_Hp of the route (paper checks:
// the vehicle never gets more than the plan expected it to spend), or the operator's budget
// (belief checks: the vehicle's own belief and usable energy keep it safe, and the budget is
// what it may spend).
double replan_basis(const protocol::Mission& mission, const VehiclePlan& plan);

// The plan of `vehicle` flying `route` (group nodes, ending at home) from `start` within
// `budget_j`. replan_basis_j is replan_basis(); a replan overrides it.
VehiclePlan describe_route(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                           const std::vector<int>& route, const protocol::Position& start,
                           double budget_j, const RouteLegs& legs);

}  // namespace waverley::planner::detail
