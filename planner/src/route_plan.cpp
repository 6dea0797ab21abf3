#include "route_plan.hpp"

#include "waverley/core/normal.hpp"
#include "waverley/flight_model/flight_matrix.hpp"
#include "waverley/solver/replan.hpp"
#include "waverley/solver/risk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace waverley::planner::detail {
namespace {

// Worlds a candidate repair or addition is probed with before the full evaluation confirms it.
constexpr int kProbeScenarios = 24;

Eigen::Vector2d at(protocol::LocalPoint p) { return {p.east_m, p.north_m}; }

protocol::LocalPoint node_position(const GroupState& g, const GroupRoute& route, int node) {
  return node == solver::ReplanProblem::kLocation
             ? route.from
             : g.nodes[static_cast<std::size_t>(node)].position;
}

std::vector<double> finite(const std::vector<double>& x) {
  std::vector<double> out;
  for (double v : x) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

// The route's energy and both risk figures from its flights. A flight that did not finish
// exceeds any budget: it counts in P(exceed) as such, and the Gaussian is fitted to the others.
struct FlownRisk {
  flight::SampleSummary route;  // over the finished flights
  double incomplete = 0.0;      // fraction of flights that did not finish
  double p_exceed_gaussian = 0.0, p_exceed_scenarios = 0.0;
};

FlownRisk flown_risk(const flight::RouteEvaluation& e, double budget) {
  FlownRisk r;
  r.route = flight::summarise(finite(e.route_j));
  const double n = std::max(1, e.scenarios);
  r.incomplete = e.incomplete / n;
  const double gaussian = r.route.count == 0 ? 1.0
                          : r.route.std > 0.0
                              ? core::normal_survival((budget - r.route.mean) / r.route.std)
                              : (r.route.mean > budget ? 1.0 : 0.0);
  r.p_exceed_gaussian = gaussian * (1.0 - r.incomplete) + r.incomplete;
  r.p_exceed_scenarios =
      static_cast<double>(std::count_if(e.route_j.begin(), e.route_j.end(),
                                        [&](double x) { return !(x <= budget); })) /
      n;
  return r;
}

double reward_of(const GroupState& g, int node) {
  return g.problem.rewards[static_cast<std::size_t>(node)];
}

bool is_task(const GroupState& g, int node) { return node > 0 && node < g.first_start; }

// The matrix energy of visiting b between a and c rather than going straight from a to c.
double detour(int a, int b, int c, const LegCost& cost) {
  return cost(a, b) + cost(b, c) - cost(a, c);
}

// The matrix's saving from removing the task at route position k.
double removal_saving(const GroupRoute& route, std::size_t k, const LegCost& cost) {
  return detour(route.nodes[k - 1], route.nodes[k], route.nodes[k + 1], cost);
}

GroupRoute without(GroupRoute route, std::size_t k) {
  route.nodes.erase(route.nodes.begin() + static_cast<std::ptrdiff_t>(k));
  return route;
}

// The position of the task whose removal loses the least reward (ties: saves the most on the
// matrix) among those whose removal lets the route fit on `probe` worlds; 0 when none does.
std::size_t least_reward_fitting_removal(const protocol::Mission& mission,
                                         const protocol::Vehicle& vehicle, const GroupState& g,
                                         const GroupRoute& route, double budget,
                                         const LegCost& cost, int probe) {
  std::vector<std::size_t> order;
  for (std::size_t k = 1; k + 1 < route.nodes.size(); ++k) {
    if (is_task(g, route.nodes[k])) order.push_back(k);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const double rx = reward_of(g, route.nodes[x]), ry = reward_of(g, route.nodes[y]);
    if (rx != ry) return rx < ry;
    return removal_saving(route, x, cost) > removal_saving(route, y, cost);
  });
  for (std::size_t k : order) {
    if (fits(fly(mission, vehicle, g, without(route, k), probe), budget, mission.planner.risk)) {
      return k;
    }
  }
  return 0;
}

// The position of the task that saves the most matrix energy per reward; 0 when none is left.
std::size_t most_saving_per_reward(const GroupState& g, const GroupRoute& route,
                                   const LegCost& cost) {
  std::size_t best = 0;
  double best_ratio = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k + 1 < route.nodes.size(); ++k) {
    if (!is_task(g, route.nodes[k])) continue;
    const double ratio =
        removal_saving(route, k, cost) / std::max(reward_of(g, route.nodes[k]), 1e-12);
    if (ratio > best_ratio) best_ratio = ratio, best = k;
  }
  return best;
}

}  // namespace

flight::RouteEvaluation fly(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                            const GroupState& g, const GroupRoute& route, int scenarios) {
  std::vector<flight::RouteStop> stops;
  for (std::size_t k = 1; k < route.nodes.size(); ++k) {
    const int node = route.nodes[k];
    if (node == route.nodes[k - 1]) continue;  // at home already: no leg
    const energy::MatrixNode& n = g.nodes[static_cast<std::size_t>(node)];
    stops.push_back({at(n.position), n.hold_s});
  }
  flight::RouteEvaluationOptions options;
  options.scenarios = scenarios;
  options.seed = mission.planner.seed;
  options.threads = mission.planner.threads;
  options.flight.navigation_from_start = route.mission_start;
  options.state_of_charge = route.state_of_charge;
  if (g.calibration) options.flight.navigation_error = g.calibration->navigation;
  const Eigen::Vector2d from = at(node_position(g, route, route.nodes.front()));
  const energy::VesselState start =
      flight::at_rest_facing(from, stops.empty() ? from : stops.front().position_m);
  return flight::evaluate_route(flight::at_speed(vehicle.vessel, vehicle.speed_mps()),
                                mission.environment, start, stops, options);
}

bool fits(const flight::RouteEvaluation& e, double budget, const protocol::RiskOptions& risk) {
  if (e.scenarios == 0) return true;
  const FlownRisk r = flown_risk(e, budget);
  switch (risk.mode) {
    case protocol::RiskMode::kExpected:
      // A flight that did not finish has no energy to average: more than a few of them and the
      // route is not one to send.
      return r.incomplete <= 0.05 && r.route.count > 0 && r.route.mean <= budget;
    case protocol::RiskMode::kGaussian:
      return r.p_exceed_gaussian <= risk.alpha;
    case protocol::RiskMode::kScenarios:
      return r.p_exceed_scenarios <= risk.alpha;
  }
  return false;
}

flight::RouteEvaluation fly_and_repair(const protocol::Mission& mission,
                                       const protocol::Vehicle& vehicle, const GroupState& g,
                                       GroupRoute& route, double budget, const LegCost& cost,
                                       int* dropped) {
  const int full = mission.planner.route_scenarios;
  const int probe = std::min(full, kProbeScenarios);
  *dropped = 0;
  flight::RouteEvaluation e = fly(mission, vehicle, g, route, full);
  while (!fits(e, budget, mission.planner.risk) && route.nodes.size() > 2) {
    // One task out if one is enough (the least reward lost, not the most energy saved: a route
    // just over its budget keeps its best task); else the task saving the most per reward, and
    // look again.
    std::size_t k = least_reward_fitting_removal(mission, vehicle, g, route, budget, cost, probe);
    bool probe_fits = k != 0;
    if (!probe_fits) {
      k = most_saving_per_reward(g, route, cost);
      if (k == 0) break;
      // The shorter route may fit already: probe it before taking out more.
      probe_fits =
          fits(fly(mission, vehicle, g, without(route, k), probe), budget, mission.planner.risk);
    }
    route = without(route, k);
    ++*dropped;
    if (probe_fits || route.nodes.size() <= 2) e = fly(mission, vehicle, g, route, full);
  }
  return e;
}

int fill_leftover(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                  const GroupState& g, GroupRoute& route, double budget, const LegCost& cost,
                  std::vector<int>& candidates, flight::RouteEvaluation& e) {
  const int full = mission.planner.route_scenarios;
  const int probe = std::min(full, kProbeScenarios);
  int added = 0;
  std::vector<int> tried;
  for (int attempt = 0; attempt < mission.planner.fill_attempts; ++attempt) {
    // The untried candidate with the most reward per matrix energy at its cheapest position.
    double best_score = -1.0;
    int best = -1;
    std::size_t best_at = 0;
    for (int b : candidates) {
      if (std::find(tried.begin(), tried.end(), b) != tried.end()) continue;
      for (std::size_t k = 1; k < route.nodes.size(); ++k) {
        const double extra = std::max(detour(route.nodes[k - 1], b, route.nodes[k], cost), 1.0);
        const double score = reward_of(g, b) / extra;
        if (score > best_score) best_score = score, best = b, best_at = k;
      }
    }
    if (best < 0) break;
    tried.push_back(best);
    GroupRoute longer = route;
    longer.nodes.insert(longer.nodes.begin() + static_cast<std::ptrdiff_t>(best_at), best);
    if (!fits(fly(mission, vehicle, g, longer, probe), budget, mission.planner.risk)) continue;
    flight::RouteEvaluation confirmed = fly(mission, vehicle, g, longer, full);
    if (!fits(confirmed, budget, mission.planner.risk)) continue;
    route = std::move(longer);
    e = std::move(confirmed);
    candidates.erase(std::find(candidates.begin(), candidates.end(), best));
    ++added;
  }
  return added;
}

void apply_flights(VehiclePlan& plan, const flight::RouteEvaluation& e, double budget) {
  plan.evaluation = "route_flights";
  plan.route_scenarios = e.scenarios;
  const std::size_t legs = std::min(plan.legs.size(), e.leg_j.size());
  for (std::size_t k = 0; k < legs; ++k) {
    PlannedLeg& leg = plan.legs[k];
    const flight::SampleSummary s = flight::summarise(e.leg_j[k]);
    leg.scenarios_j = e.leg_j[k];
    // A leg no flight finished (a battery the report says is spent) keeps the matrix's figures.
    if (s.count == 0) continue;
    leg.mean_j = s.mean;
    leg.std_j = s.std;
    leg.p05_j = s.p05;
    leg.p50_j = s.p50;
    leg.p95_j = s.p95;
  }
  const FlownRisk r = flown_risk(e, budget);
  if (r.route.count > 0) {
    plan.energy_mean_j = r.route.mean;
    plan.energy_std_j = r.route.std;
  }
  std::vector<double> all = e.route_j;  // the unfinished flights at +infinity, in the quantiles
  std::sort(all.begin(), all.end());
  plan.energy_p05_j = flight::quantile_sorted(all, 0.05);
  plan.energy_p50_j = flight::quantile_sorted(all, 0.50);
  plan.energy_p95_j = flight::quantile_sorted(all, 0.95);
  plan.duration_mean_s = flight::summarise(e.duration_s).mean;
  plan.route_scenarios_j = e.route_j;
  plan.p_exceed_gaussian = r.p_exceed_gaussian;
  plan.p_exceed_scenarios = r.p_exceed_scenarios;
}

}  // namespace waverley::planner::detail
