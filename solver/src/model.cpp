#include "model.hpp"

#include <algorithm>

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
  for (int i = 0; i < n_; ++i) {
    if (special[i]) continue;
    bool reachable = false;
    for (const auto& mv : vehicles_) {
      if (mv.usable && Cost(mv.start, i) + Cost(i, mv.end) <= mv.limit) {
        reachable = true;
        break;
      }
    }
    if (reachable) {
      customers_.push_back(i);
      is_customer_[i] = 1;
      upper_bound_ += reward_[i];
    }
  }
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
