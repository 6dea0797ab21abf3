// Internal view of a Problem used by the search: prefixes folded into each vehicle's start and
// budget, unreachable customers dropped, and the risk check as one function.
#pragma once

#include <limits>
#include <vector>

#include "waverley/solver/options.hpp"
#include "waverley/solver/problem.hpp"

namespace waverley::solver::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Relative slack on budgets: the search keeps a route when cost <= budget * (1 + kBudgetRelTol),
// which is tighter than the 1e-9 the product promises, leaving room for summation order.
inline constexpr double kBudgetRelTol = 1e-10;

struct ModelVehicle {
  int start = 0;  // the free part starts here: the last node of the prefix, or the real start
  int end = 0;
  double budget = 0.0;      // what is left after the prefix
  double limit = 0.0;       // budget with tolerance, what checks compare against
  bool usable = false;      // can go start -> end within budget
  std::vector<int> prefix;  // real start followed by the fixed prefix (for output and risk)
  double prefix_cost = 0.0;
  double full_budget = 0.0;
};

class Model {
 public:
  Model(const Problem& problem, const RiskOptions& risk);

  double Cost(int i, int j) const { return cost_[static_cast<size_t>(i) * n_ + j]; }
  const double* Row(int i) const { return cost_.data() + static_cast<size_t>(i) * n_; }
  // Cost added by visiting x between p and n (or saved by leaving it out): the one formula of
  // insertion and removal deltas.
  double Detour(int p, int x, int n) const { return Cost(p, x) + Cost(x, n) - Cost(p, n); }
  int num_nodes() const { return n_; }
  double Reward(int i) const { return reward_[i]; }
  const std::vector<ModelVehicle>& vehicles() const { return vehicles_; }
  const ModelVehicle& vehicle(int v) const { return vehicles_[v]; }
  int num_vehicles() const { return static_cast<int>(vehicles_.size()); }
  // Customers some vehicle can reach alone, in increasing index order.
  const std::vector<int>& customers() const { return customers_; }
  bool IsCustomer(int i) const { return is_customer_[i] != 0; }
  // Sum of the rewards of customers(): an upper bound on any solution's reward.
  double UpperBound() const { return upper_bound_; }
  bool infeasible() const { return infeasible_; }
  bool has_risk() const { return risk_active_; }
  const Problem& problem() const { return *problem_; }

  // Cost of start -> nodes... -> end for vehicle v.
  double RouteCost(int v, const std::vector<int>& nodes) const;
  // Full check of a free part: cost within limit and the risk constraint.
  bool Feasible(int v, const std::vector<int>& nodes, double cost) const;
  // Risk constraint only (true when no risk mode is active).
  bool RiskOk(int v, const std::vector<int>& nodes) const;
  // The full output route: prefix, nodes, end.
  std::vector<int> FullRoute(int v, const std::vector<int>& nodes) const;

 private:
  // Shortest path costs from `source` to every node (reverse: from every node to `source`).
  std::vector<double> ShortestFrom(int source, bool reverse) const;

  const Problem* problem_;
  RiskOptions risk_;
  bool risk_active_ = false;
  int n_ = 0;
  std::vector<double> cost_;
  std::vector<double> reward_;
  std::vector<ModelVehicle> vehicles_;
  std::vector<int> customers_;
  std::vector<char> is_customer_;
  double upper_bound_ = 0.0;
  bool infeasible_ = false;
};

}  // namespace waverley::solver::internal
