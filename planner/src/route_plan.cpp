#include "route_plan.hpp"

#include "waverley/core/normal.hpp"
#include "waverley/energy_model/battery_model.hpp"
#include "waverley/flight_model/flight_matrix.hpp"
#include "waverley/solver/replan.hpp"
#include "waverley/solver/risk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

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

// What the vehicle learned of each scenario of `e`: its weight (normalised; a world the vehicle
// did not weigh gets the mean of those it did), and the scale on its energies with its spread
// (the vehicle's overall scale where it said none). All alike when nothing was learned.
struct LearnedWorlds {
  std::vector<double> weight, scale, scale_std;
};
LearnedWorlds learned_worlds(const flight::RouteEvaluation& e, const VehicleBelief& b) {
  const auto n = static_cast<std::size_t>(e.scenarios);
  LearnedWorlds out{std::vector<double>(n, 1.0), std::vector<double>(n, b.energy_scale),
                    std::vector<double>(n, b.energy_scale_std)};
  if (!b.worlds.empty()) {
    double mean = 0.0;
    for (const auto& [world, w] : b.worlds) mean += w.weight;
    mean /= static_cast<double>(b.worlds.size());
    for (std::size_t s = 0; s < n; ++s) {
      const auto it = b.worlds.find(static_cast<int>(s));
      if (it == b.worlds.end()) {
        out.weight[s] = mean;
        continue;
      }
      out.weight[s] = it->second.weight;
      out.scale[s] = it->second.scale;
      out.scale_std[s] = it->second.scale_std;
    }
  }
  double total = 0.0;
  for (double x : out.weight) total += x;
  for (double& x : out.weight) x = total > 0.0 ? x / total : 1.0 / static_cast<double>(n);
  return out;
}

// Weighted mean and standard deviation of the finite values.
std::pair<double, double> weighted_moments(const std::vector<double>& x,
                                           const std::vector<double>& w) {
  double sw = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) sw += w[i], mean += w[i] * x[i];
  }
  if (!(sw > 0.0)) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
  mean /= sw;
  double var = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) var += w[i] * (x[i] - mean) * (x[i] - mean);
  }
  return {mean, std::sqrt(var / sw)};
}

// P(X > 0) for X ~ N(mean, std^2); a step at mean when std = 0.
double gaussian_above(double mean, double std) {
  return std > 0.0 ? core::normal_survival(-mean / std) : (mean > 0.0 ? 1.0 : 0.0);
}

// P(margin < 0) from the worlds themselves: each world's margin smoothed by a Gaussian of its own
// spread (`spread`: the capacity's, the learned scale's) widened by Silverman's bandwidth, 0.9 σ
// n_eff^(-1/5). Not a Gaussian fitted to the margins: the flown route energies' upper tail is
// lighter than a Gaussian's (waverley-medium's route flown 2,949 times: the dearest at 2.55 σ),
// and a fitted Gaussian turns a route that never runs out into one past the bound.
double kernel_below_zero(const std::vector<double>& margin, const std::vector<double>& w,
                         const std::vector<double>& spread, double margin_std) {
  double sw = 0.0, sw2 = 0.0;
  for (std::size_t i = 0; i < margin.size(); ++i) {
    if (std::isfinite(margin[i])) sw += w[i], sw2 += w[i] * w[i];
  }
  if (!(sw > 0.0)) return 1.0;
  const double bandwidth = 0.9 * margin_std * std::pow(sw * sw / sw2, -0.2);
  double p = 0.0;
  for (std::size_t i = 0; i < margin.size(); ++i) {
    if (std::isfinite(margin[i])) {
      p += w[i] * gaussian_above(-margin[i], std::hypot(bandwidth, spread[i]));
    }
  }
  return p / sw;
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
                                         const GroupRoute& route, const RouteLimits& limits,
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
    if (fits(fly(mission, vehicle, g, without(route, k), probe), limits)) {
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
                            const GroupState& g, const GroupRoute& route, int scenarios,
                            bool home_legs) {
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
  options.home_legs = home_legs;
  if (g.calibration) options.flight.navigation_error = g.calibration->navigation;
  const Eigen::Vector2d from = at(node_position(g, route, route.nodes.front()));
  const energy::VesselState start =
      flight::at_rest_facing(from, stops.empty() ? from : stops.front().position_m);
  return flight::evaluate_route(flight::at_speed(vehicle.vessel, vehicle.speed_mps()),
                                route.weather.value_or(mission.environment), start, stops, options);
}

RouteLimits route_limits(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                         const GroupRoute& route, double budget_j) {
  return {budget_j,
          mission.planner.risk,
          energy::battery_model(vehicle.vessel.battery),
          route.state_of_charge,
          vehicle.vessel.hotel.mean_w,
          route.learned};
}

FlownRisk flown_risk(const flight::RouteEvaluation& e, const RouteLimits& limits) {
  FlownRisk r;
  const LearnedWorlds learned = learned_worlds(e, limits.learned);
  const std::vector<double>& w = learned.weight;
  const auto n = static_cast<std::size_t>(e.scenarios);
  std::vector<double> route(n), margin(n);
  std::vector<double> usable(n, std::numeric_limits<double>::quiet_NaN()), scale_spread(n, 0.0);
  double over_budget = 0.0, out = 0.0, scale_var = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    route[s] = learned.scale[s] * e.route_j[s];
    if (!std::isfinite(route[s])) {
      r.incomplete += w[s];
      margin[s] = route[s] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    ++r.finished;
    usable[s] = limits.learned.usable_j.value_or(
        limits.battery.usable_energy_j(limits.state_of_charge, limits.cutoff_load_w));
    margin[s] = usable[s] - route[s];
    if (route[s] > limits.budget_j) over_budget += w[s];
    if (margin[s] < 0.0) out += w[s];
    // The scale's own spread in this world, on its energy.
    scale_spread[s] = learned.scale_std[s] * e.route_j[s];
    scale_var += w[s] * scale_spread[s] * scale_spread[s];
  }
  const double finished = 1.0 - r.incomplete;
  std::tie(r.mean_j, r.std_j) = weighted_moments(route, w);
  if (r.finished == 0) {
    r.p_exceed_gaussian = r.p_exceed_scenarios = r.p_run_out = 1.0;
    return r;
  }
  r.usable_j = weighted_moments(usable, w).first;
  // The capacity's spread, (soc - cutoff) x sigma_C, or the vehicle's own estimate's.
  r.usable_std_j = limits.learned.usable_std_j.value_or(r.usable_j / limits.battery.capacity_j *
                                                        limits.battery.capacity_std_j);
  const double scale_std = std::sqrt(scale_var / finished);
  r.p_exceed_gaussian = r.incomplete + finished * gaussian_above(r.mean_j - limits.budget_j,
                                                                 std::hypot(r.std_j, scale_std));
  r.p_exceed_scenarios = r.incomplete + over_budget;
  std::vector<double> spread(n);
  for (std::size_t s = 0; s < n; ++s) spread[s] = std::hypot(scale_spread[s], r.usable_std_j);
  const double margin_std = weighted_moments(margin, w).second;
  r.p_run_out =
      r.incomplete + std::max(finished * kernel_below_zero(margin, w, spread, margin_std), out);
  return r;
}

bool fits(const flight::RouteEvaluation& e, const RouteLimits& limits) {
  if (e.scenarios == 0) return true;
  const FlownRisk r = flown_risk(e, limits);
  if (limits.risk.run_out_alpha > 0.0 && r.p_run_out > limits.risk.run_out_alpha) return false;
  switch (limits.risk.mode) {
    case protocol::RiskMode::kExpected:
      // A flight that did not finish has no energy to average: more than a few of them and the
      // route is not one to send.
      return r.incomplete <= 0.05 && r.finished > 0 && r.mean_j <= limits.budget_j;
    case protocol::RiskMode::kGaussian:
      return r.p_exceed_gaussian <= limits.risk.alpha;
    case protocol::RiskMode::kScenarios:
      return r.p_exceed_scenarios <= limits.risk.alpha;
  }
  return false;
}

flight::RouteEvaluation fly_and_repair(const protocol::Mission& mission,
                                       const protocol::Vehicle& vehicle, const GroupState& g,
                                       GroupRoute& route, double budget, const LegCost& cost,
                                       int* dropped) {
  const int full = mission.planner.route_scenarios;
  const int probe = std::min(full, kProbeScenarios);
  const RouteLimits limits = route_limits(mission, vehicle, route, budget);
  *dropped = 0;
  flight::RouteEvaluation e = fly(mission, vehicle, g, route, full, true);
  while (!fits(e, limits) && route.nodes.size() > 2) {
    // One task out if one is enough (the least reward lost, not the most energy saved: a route
    // just over its budget keeps its best task); else the task saving the most per reward, and
    // look again.
    std::size_t k = least_reward_fitting_removal(mission, vehicle, g, route, limits, cost, probe);
    bool probe_fits = k != 0;
    if (!probe_fits) {
      k = most_saving_per_reward(g, route, cost);
      if (k == 0) break;
      // The shorter route may fit already: probe it before taking out more.
      probe_fits = fits(fly(mission, vehicle, g, without(route, k), probe), limits);
    }
    route = without(route, k);
    ++*dropped;
    if (probe_fits || route.nodes.size() <= 2) e = fly(mission, vehicle, g, route, full, true);
  }
  return e;
}

int fill_leftover(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                  const GroupState& g, GroupRoute& route, double budget, const LegCost& cost,
                  std::vector<int>& candidates, flight::RouteEvaluation& e) {
  const int full = mission.planner.route_scenarios;
  const int probe = std::min(full, kProbeScenarios);
  const RouteLimits limits = route_limits(mission, vehicle, route, budget);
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
    if (!fits(fly(mission, vehicle, g, longer, probe), limits)) continue;
    flight::RouteEvaluation confirmed = fly(mission, vehicle, g, longer, full, true);
    if (!fits(confirmed, limits)) continue;
    route = std::move(longer);
    e = std::move(confirmed);
    candidates.erase(std::find(candidates.begin(), candidates.end(), best));
    ++added;
  }
  return added;
}

namespace {

// The worlds of the completed flights, for the onboard belief.
protocol::RouteWorlds route_worlds(const flight::RouteEvaluation& e, const GroupRoute& route,
                                   const RouteLegs& legs) {
  protocol::RouteWorlds w;
  const std::size_t n_legs = route.nodes.size() - 1;
  if (e.leg_j.size() != n_legs) return w;  // a route with no leg to fly (home to home)
  w.leg_j.resize(n_legs);
  w.leg_s.resize(n_legs);
  w.home_j.resize(n_legs);
  for (std::size_t s = 0; s < static_cast<std::size_t>(e.scenarios); ++s) {
    if (!std::isfinite(e.route_j[s])) continue;
    w.index.push_back(static_cast<int>(s));
    w.wind_east_mps.push_back(e.wind_east_mps[s]);
    w.wind_north_mps.push_back(e.wind_north_mps[s]);
    for (std::size_t k = 0; k < n_legs; ++k) {
      w.leg_j[k].push_back(e.leg_j[k][s]);
      w.leg_s[k].push_back(e.leg_s[k][s]);
      // Home from the leg's start: flown where the evaluation flew it (the last leg is its own
      // way home); else the matrix's same world (its scenario s is the route flights' world s).
      const int from = route.nodes[k];
      const double flown =
          e.home_j.empty() ? std::numeric_limits<double>::quiet_NaN() : e.home_j[k][s];
      w.home_j[k].push_back(std::isfinite(flown) ? flown
                            : k + 1 == n_legs    ? e.leg_j[k][s]
                            : from == 0          ? 0.0
                                                 : static_cast<double>(legs.samples(from, 0)[s]));
    }
  }
  return w;
}

}  // namespace

void apply_flights(VehiclePlan& plan, const flight::RouteEvaluation& e, const RouteLimits& limits,
                   const GroupRoute& route, const RouteLegs& legs) {
  plan.evaluation = "route_flights";
  plan.route_scenarios = e.scenarios;
  const std::size_t n_legs = std::min(plan.legs.size(), e.leg_j.size());
  for (std::size_t k = 0; k < n_legs; ++k) {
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
  // The route's figures are its flights' (the worlds as the physics flies them); its risk
  // figures are what the limits make of them (a replan's: with what the vehicle learned).
  std::vector<double> finished;
  for (double x : e.route_j) {
    if (std::isfinite(x)) finished.push_back(x);
  }
  const flight::SampleSummary flown = flight::summarise(finished);
  if (flown.count > 0) {
    plan.energy_mean_j = flown.mean;
    plan.energy_std_j = flown.std;
  }
  const FlownRisk r = flown_risk(e, limits);
  std::vector<double> all = e.route_j;  // the unfinished flights at +infinity, in the quantiles
  std::sort(all.begin(), all.end());
  plan.energy_p05_j = flight::quantile_sorted(all, 0.05);
  plan.energy_p50_j = flight::quantile_sorted(all, 0.50);
  plan.energy_p95_j = flight::quantile_sorted(all, 0.95);
  plan.duration_mean_s = flight::summarise(e.duration_s).mean;
  plan.route_scenarios_j = e.route_j;
  plan.p_exceed_gaussian = r.p_exceed_gaussian;
  plan.p_exceed_scenarios = r.p_exceed_scenarios;
  plan.p_run_out = r.p_run_out;
  plan.supervisor.usable_j = r.usable_j;
  plan.supervisor.usable_std_j = r.usable_std_j;
  plan.worlds = route_worlds(e, route, legs);
}

}  // namespace waverley::planner::detail
