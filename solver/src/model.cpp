#include "model.hpp"

#include <algorithm>
#include <limits>

#include "waverley/solver/risk.hpp"

namespace waverley::solver::internal {

Model::Model(const Problem& problem, const RiskOptions& risk)
    : problem_(&problem), risk_(risk), n_(problem.num_nodes), cost_(problem.cost) {
  risk_active_ = problem.scenarios != nullptr && risk.mode != RiskMode::kExpected;
  reward_ = problem.rewards;
  std::vector<char> special(n_, 0);
  for (const auto& spec : problem.vehicles) {
    special[spec.start] = 1;
    special[spec.end] = 1;
    for (int p : spec.fixed_prefix) special[p] = 1;
  }
  for (const auto& spec : problem.vehicles) {
    ModelVehicle mv;
    mv.prefix.push_back(spec.start);
    int at = spec.start;
    for (int p : spec.fixed_prefix) {
      mv.prefix_cost += Cost(at, p);
      mv.prefix.push_back(p);
      at = p;
    }
    mv.start = at;
    mv.end = spec.end;
    mv.full_budget = spec.budget;
    mv.budget = spec.budget - mv.prefix_cost;
    // The tolerance is relative to the vehicle's whole budget, the figure the promise is about.
    mv.limit = mv.budget + spec.budget * kBudgetRelTol;
    mv.usable = Cost(mv.start, mv.end) <= mv.limit;
    vehicles_.push_back(std::move(mv));
  }
  for (size_t v = 0; v < vehicles_.size(); ++v) {
    if (!vehicles_[v].usable && !problem.vehicles[v].fixed_prefix.empty()) infeasible_ = true;
    if (vehicles_[v].usable && !RiskOk(static_cast<int>(v), {})) {
      vehicles_[v].usable = false;
      if (!problem.vehicles[v].fixed_prefix.empty()) infeasible_ = true;
    }
  }
  is_customer_.assign(n_, 0);
  // A customer is kept when some vehicle could reach it at all: shortest path from the start to
  // it plus shortest path from it to the end within the budget. Shortest paths, not direct legs,
  // because a cost matrix need not satisfy the triangle inequality (a detour may be cheaper).
  std::vector<char> reachable_any(n_, 0);
  for (const auto& mv : vehicles_) {
    if (!mv.usable) continue;
    const std::vector<double> from = ShortestFrom(mv.start, false);
    const std::vector<double> to = ShortestFrom(mv.end, true);
    for (int i = 0; i < n_; ++i) {
      if (from[i] + to[i] <= mv.limit) reachable_any[i] = 1;
    }
  }
  for (int i = 0; i < n_; ++i) {
    if (special[i]) continue;
    const bool reachable = reachable_any[i] != 0;
    if (reachable) {
      customers_.push_back(i);
      is_customer_[i] = 1;
      upper_bound_ += reward_[i];
    }
  }
}

std::vector<double> Model::ShortestFrom(int source, bool reverse) const {
  // Dense Dijkstra (costs are >= 0): O(n^2).
  std::vector<double> dist(n_, std::numeric_limits<double>::infinity());
  std::vector<char> fixed(n_, 0);
  dist[source] = 0.0;
  for (int round = 0; round < n_; ++round) {
    int u = -1;
    for (int i = 0; i < n_; ++i) {
      if (!fixed[i] && (u < 0 || dist[i] < dist[u])) u = i;
    }
    if (u < 0 || dist[u] == std::numeric_limits<double>::infinity()) break;
    fixed[u] = 1;
    for (int i = 0; i < n_; ++i) {
      if (fixed[i] || i == u) continue;
      const double c = dist[u] + (reverse ? Cost(i, u) : Cost(u, i));
      if (c < dist[i]) dist[i] = c;
    }
  }
  return dist;
}

double Model::RouteCost(int v, const std::vector<int>& nodes) const {
  const auto& mv = vehicles_[v];
  double c = 0.0;
  int at = mv.start;
  for (int i : nodes) {
    c += Cost(at, i);
    at = i;
  }
  return c + Cost(at, mv.end);
}

std::vector<int> Model::FullRoute(int v, const std::vector<int>& nodes) const {
  const auto& mv = vehicles_[v];
  std::vector<int> full = mv.prefix;
  full.insert(full.end(), nodes.begin(), nodes.end());
  full.push_back(mv.end);
  return full;
}

bool Model::RiskOk(int v, const std::vector<int>& nodes) const {
  if (!risk_active_) return true;
  return RouteSatisfiesRisk(*problem_->scenarios, risk_, FullRoute(v, nodes),
                            vehicles_[v].full_budget);
}

bool Model::Feasible(int v, const std::vector<int>& nodes, double cost) const {
  return cost <= vehicles_[v].limit && RiskOk(v, nodes);
}

}  // namespace waverley::solver::internal
