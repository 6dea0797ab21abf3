// Shoreside replan (SPEC §3): a vehicle reports what it completed and skipped, where it is and
// how much energy it has used; the reduced problem keeps the tasks neither completed nor skipped,
// starts at the reported location and gets the energy that is left.
#pragma once

#include <vector>

#include "waverley/solver/options.hpp"
#include "waverley/solver/problem.hpp"
#include "waverley/solver/result.hpp"

namespace waverley::solver {

enum class ReplanBudget {
  // The paper: e_b <- mu_Hp - E(k), mu_Hp = expected cost of the vehicle's previous route.
  kPlanMeanMinusConsumed,
  // battery_capacity - E(k) - reserve.
  kBatteryMinusReserve,
};

struct ReplanRequest {
  int vehicle = 0;             // index of the reporting vehicle in the previous problem
  std::vector<int> completed;  // node indices (previous problem) done
  std::vector<int> skipped;    // node indices given up by the task-skip heuristic
  // Where the vehicle is: an existing node (location_node >= 0) or a new node whose outgoing
  // legs are given (location_node < 0): location_cost[j] = cost of the leg L -> j for every node j
  // of the previous problem (re-simulated legs from L, SPEC §2).
  int location_node = -1;
  std::vector<double> location_cost;
  // Optional per-scenario samples of the legs L -> j, [j][s] (num_nodes * NS floats), when the
  // previous problem had a scenario matrix. Without them the new legs are taken as certain.
  std::vector<float> location_samples;
  double energy_consumed = 0.0;  // E(k), in cost units
  ReplanBudget budget_mode = ReplanBudget::kPlanMeanMinusConsumed;
  double battery_capacity = 0.0;  // kBatteryMinusReserve only
  double reserve = 0.0;           // kBatteryMinusReserve only
  // Keep tasks routed to the other vehicles out of the reduced problem (they are still theirs).
  bool exclude_other_vehicles_tasks = true;

  bool IsValid(int num_nodes, int num_vehicles, std::string* error) const;
};

// The reduced single-vehicle problem and how its nodes map back.
struct ReplanProblem {
  static constexpr int kLocation = -1;  // original index reported for a new location node
  Problem problem;
  std::vector<int> to_original;  // reduced node -> previous node, or kLocation
  std::vector<int> warm_start;   // remaining planned sequence, reduced indices
  double budget = 0.0;
};

// Builds the reduced problem. `previous_route` is the vehicle's full previous route (start ...
// end, previous indices); its remaining part becomes the warm start. `previous_routes` are all
// vehicles' routes (for exclude_other_vehicles_tasks). Throws std::invalid_argument on bad input.
ReplanProblem BuildReplanProblem(const Problem& previous,
                                 const std::vector<std::vector<int>>& previous_routes,
                                 const ReplanRequest& request);

struct ReplanResult {
  ReplanProblem reduced;
  SolveResult result;               // in reduced indices
  std::vector<int> route_original;  // the new route in previous indices (location = kLocation)
};

// BuildReplanProblem + Solve warm-started from the remaining sequence.
ReplanResult Replan(const Problem& previous, const std::vector<std::vector<int>>& previous_routes,
                    const ReplanRequest& request, SolverOptions options);

}  // namespace waverley::solver
