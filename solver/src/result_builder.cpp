#include "result_builder.hpp"

#include "waverley/solver/risk.hpp"

namespace waverley::solver::internal {

SolveResult BuildResult(const Model& model, const Tour& tour, double seconds) {
  const Problem& p = model.problem();
  SolveResult r;
  r.seconds = seconds;
  r.routes.resize(static_cast<size_t>(model.num_vehicles()));
  double prefix_reward = 0.0;
  for (int v = 0; v < model.num_vehicles(); ++v) {
    RoutePlan& plan = r.routes[v];
    const auto& mv = model.vehicle(v);
    for (size_t k = 1; k < mv.prefix.size(); ++k) prefix_reward += p.rewards[mv.prefix[k]];
    if (!mv.usable) continue;
    plan.nodes = model.FullRoute(v, tour.routes[v].nodes);
    for (size_t k = 1; k < plan.nodes.size(); ++k) {
      plan.cost += p.Cost(plan.nodes[k - 1], plan.nodes[k]);
      if (k + 1 < plan.nodes.size()) plan.reward += p.rewards[plan.nodes[k]];
    }
    if (p.scenarios != nullptr) {
      plan.has_risk = true;
      plan.risk = EvaluateRouteRisk(*p.scenarios, plan.nodes, p.vehicles[v].budget);
    }
    r.reward += plan.reward;
    r.total_cost += plan.cost;
  }
  r.upper_bound = model.UpperBound() + prefix_reward;
  return r;
}

}  // namespace waverley::solver::internal
