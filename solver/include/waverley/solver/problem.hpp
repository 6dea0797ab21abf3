// The team orienteering problem on a cost matrix: which nodes each vehicle visits, and in which
// order, so that the reward collected is largest while every route's cost stays within its
// vehicle's budget. Costs are energies (or times, or distances); the matrix may be asymmetric.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace waverley::solver {

class ScenarioMatrix;

struct VehicleSpec {
  double budget = 0.0;  // the largest route cost allowed, in the cost matrix's units
  int start = 0;        // node the route leaves from
  int end = 0;          // node the route arrives at (may equal start: home)
  // Nodes the route must visit first, in this order, right after start (e.g. the task a vehicle
  // is already committed to). The search never moves or drops them.
  std::vector<int> fixed_prefix;
};

// Node indices are 0-based into `cost` (row-major, num_nodes × num_nodes, cost[i * n + j] is the
// cost of the leg i → j). Every node that is no vehicle's start or end is a customer; the start
// and end nodes' rewards are ignored. The diagonal is ignored.
struct Problem {
  int num_nodes = 0;
  std::vector<double> cost;
  std::vector<double> rewards;
  std::vector<VehicleSpec> vehicles;
  // Optional per-leg energy samples for the risk modes (see risk.hpp). When set, `cost` should
  // hold the scenario means (ScenarioMatrix::Means()); the search plans on `cost`.
  std::shared_ptr<const ScenarioMatrix> scenarios;

  double Cost(int i, int j) const { return cost[static_cast<size_t>(i) * num_nodes + j]; }
  // Checks sizes, indices, finiteness and signs; names the offending field in *error.
  bool IsValid(std::string* error) const;
};

// Euclidean (double precision, unrounded) problem with identical vehicles: the Chao / OP formats.
Problem MakeEuclideanProblem(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& rewards, int num_vehicles, double budget,
                             int start, int end);

}  // namespace waverley::solver
