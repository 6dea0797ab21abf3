// A mission plan: which tasks each vehicle visits, in which order, what every leg is expected to
// cost, and the risk that the route's energy exceeds the vehicle's budget, both under the Gaussian
// sum of independent legs and from the common-random-number scenarios.
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace waverley::planner {

struct PlannedLeg {
  std::string from, to;
  double mean_j = 0.0, std_j = 0.0;
};

struct VehiclePlan {
  std::string vehicle;
  double budget_j = 0.0;
  std::vector<std::string> tasks;  // in visiting order, without home
  std::vector<PlannedLeg> legs;    // start -> ... -> home
  double reward = 0.0;
  double energy_mean_j = 0.0;
  double energy_std_j = 0.0;  // sqrt of the sum of leg variances
  double p_exceed_gaussian = 0.0;
  double p_exceed_scenarios = 0.0;
};

struct PlanTimings {
  double matrix_s = 0.0;
  double solve_s = 0.0;
};

struct Plan {
  std::string mission;
  std::string status;  // the solver's: optimal, feasible, time_limit, infeasible
  // How the routes were found: "top" (team orienteering on one shared matrix), "ordered" (the
  // mission's task order kept, tasks dropped to fit) or "sequential" (vehicles with different
  // vessels, each planned on its own matrix in turn).
  std::string method;
  std::vector<VehiclePlan> vehicles;
  std::vector<std::string> unassigned;
  double reward = 0.0;
  double reward_available = 0.0;
  int samples = 0, scenarios = 0;
  double normality_rejected_fraction = 0.0;
  PlanTimings timings;
};

using PlanProgress = energy::ProgressCallback;

// Throws waverley::Error for missions that cannot be planned (no vehicles, invalid options).
Plan plan_mission(const protocol::Mission& mission, const PlanProgress& progress = {});

nlohmann::json to_json(const Plan& plan);

}  // namespace waverley::planner
