#include "waverley/planner/replan.hpp"

#include "measured_weather.hpp"
#include "planner_support.hpp"
#include "route_description.hpp"
#include "route_plan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"
#include "waverley/solver/replan.hpp"
#include "waverley/solver/risk.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace waverley::planner {
namespace {

std::size_t vehicle_index(const protocol::Mission& mission, const std::string& id) {
  for (std::size_t v = 0; v < mission.vehicles.size(); ++v) {
    if (mission.vehicles[v].id == id) return v;
  }
  throw Error(ErrorCode::kNotFound, "the mission has no vehicle " + id);
}

// Checks that every id is a mission task; returns their indices.
void check_tasks(const protocol::Mission& mission, const std::vector<std::string>& ids,
                 const char* field) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const bool known = std::any_of(mission.tasks.begin(), mission.tasks.end(),
                                   [&](const protocol::Task& t) { return t.id == ids[k]; });
    if (!known) {
      throw Error(ErrorCode::kInvalidField, "unknown task \"" + ids[k] + "\"",
                  std::string(field) + "/" + std::to_string(k));
    }
  }
}

// Where the vehicle is, in both frames.
protocol::Position request_location(const protocol::Mission& mission,
                                    const ReplanRequest& request) {
  const protocol::LocalFrame frame(mission.home_geo);
  protocol::Position location;
  if (request.location_geo) {
    location.geo = *request.location_geo;
    location.local = frame.to_local(location.geo);
  } else {
    location.local = request.location_local;
    location.geo = frame.to_latlon(location.local);
  }
  return location;
}

// Nodes that are no longer this vehicle's to visit: completed or skipped, or someone else's.
std::set<int> done_nodes(const GroupState& g, const ReplanRequest& request) {
  std::set<int> done;
  for (const auto* list : {&request.completed, &request.skipped, &request.unavailable}) {
    for (const std::string& id : *list) {
      if (const int node = g.node_of_task(id); node > 0) done.insert(node);
    }
  }
  return done;
}

// Where the new route starts: a node whose row the matrix already has (home, the vehicle's
// start, or a task it is done with; at a task still to do, its row would drop it), or the
// location itself with its legs simulated (flight mode: flown from rest there).
struct RouteStart {
  int node = solver::ReplanProblem::kLocation;
  energy::LegRow row;  // the legs from the location when node is kLocation
};
RouteStart route_start(const protocol::Mission& mission, const GroupState& g, std::size_t k,
                       const protocol::Position& location, const std::set<int>& done,
                       const ReplanOptions& options, ReplanOutcome& out) {
  RouteStart start;
  double nearest = options.at_node_radius_m;
  for (int node = 0; node < g.matrix.size(); ++node) {
    const bool usable = node == 0 || node == g.start_node[k] || done.count(node) > 0;
    const double d =
        protocol::distance_m(location.local, g.nodes[static_cast<std::size_t>(node)].position);
    if (usable && d <= nearest) nearest = d, start.node = node;
  }
  if (start.node >= 0) {
    out.at_node = g.nodes[static_cast<std::size_t>(start.node)].id;
    return start;
  }
  start.row = g.rows->row(location.local);
  if (g.calibration) {
    flight::scale_row_to_flights(start.row, location.local, g.nodes,
                                 mission.vehicles[g.vehicles[k]].vessel, mission.environment,
                                 g.trajectory, *g.calibration);
  }
  out.row_samples = start.row.samples;
  out.row_s = start.row.seconds;
  return start;
}

// The solver's new route (group nodes, location = kLocation), warm-started from what is left of
// the current one; sets the status. Empty when nothing fits.
std::vector<int> solve_replan(const protocol::Mission& mission, const GroupState& g,
                              const solver::Problem& problem, std::size_t k,
                              const RouteStart& start, const std::set<int>& done,
                              const ReplanRequest& request, const ReplanOptions& options,
                              ReplanOutcome& out) {
  solver::ReplanRequest r;
  r.vehicle = static_cast<int>(k);
  r.completed.assign(done.begin(), done.end());
  r.location_node = start.node;
  if (start.node < 0) {
    r.location_cost = start.row.mean_j;
    if (g.matrix.scenarios() > 0) r.location_samples = start.row.scenarios_j;
  }
  r.energy_consumed = request.energy_consumed_j;
  // budget = basis - E(k): the basis is passed as a "capacity" with no reserve, so that the
  // solver need not know which route the basis came from.
  r.budget_mode = solver::ReplanBudget::kBatteryMinusReserve;
  r.battery_capacity = request.replan_basis_j;
  r.reserve = 0.0;
  r.exclude_other_vehicles_tasks = false;  // `unavailable` already says which are theirs
  std::vector<std::vector<int>> routes(g.vehicles.size());
  for (std::size_t v = 0; v < g.vehicles.size(); ++v) routes[v] = {g.start_node[v], 0};
  // The remaining planned sequence, for the warm start.
  std::vector<int>& own = routes[k];
  own.pop_back();
  for (const std::string& id : request.route) {
    if (const int node = g.node_of_task(id); node > 0 && !done.count(node)) own.push_back(node);
  }
  own.push_back(0);
  solver::SolverOptions solver_options;
  solver_options.time_limit_seconds = out.time_limit_s;
  solver_options.seed = mission.planner.seed;
  solver_options.threads = options.solver_threads;
  solver_options.risk = detail::risk_options(mission.planner.risk);
  solver::ReplanResult result;
  try {
    result = solver::Replan(problem, routes, r, solver_options);
  } catch (const std::invalid_argument& e) {
    throw Error(ErrorCode::kInvalidField, std::string("replan: ") + e.what());
  }
  out.status = detail::plan_status(result.result.status);
  return result.route_original;
}

}  // namespace

bool ReplanOptions::IsValid(std::string* error) const {
  if (!std::isfinite(time_limit_s)) return invalid(error, "time_limit_s must be finite");
  if (!(std::isfinite(max_time_limit_s) && max_time_limit_s > 0.0)) {
    return invalid(error, "max_time_limit_s must be > 0");
  }
  if (solver_threads < 1) return invalid(error, "solver_threads must be >= 1");
  if (!(std::isfinite(at_node_radius_m) && at_node_radius_m >= 0.0)) {
    return invalid(error, "at_node_radius_m must be >= 0");
  }
  return true;
}

ReplanOutcome replan_vehicle(const protocol::Mission& mission, PlanState& state,
                             const ReplanRequest& request, const ReplanOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (std::string why; !options.IsValid(&why))
    throw std::invalid_argument("replan options: " + why);
  const std::size_t vehicle = vehicle_index(mission, request.vehicle);
  check_tasks(mission, request.completed, "/completed");
  check_tasks(mission, request.skipped, "/skipped");
  if (!std::isfinite(request.energy_consumed_j) || request.energy_consumed_j < 0.0) {
    throw Error(ErrorCode::kInvalidField, "expected a number >= 0", "/energy_consumed_j");
  }
  const GroupState& g = ensure_group(mission, state, vehicle);
  const std::size_t k = static_cast<std::size_t>(
      std::find(g.vehicles.begin(), g.vehicles.end(), vehicle) - g.vehicles.begin());
  const protocol::Vehicle& spec = mission.vehicles[vehicle];

  ReplanOutcome out;
  const protocol::Position location = request_location(mission, request);
  const std::set<int> done = done_nodes(g, request);
  const RouteStart from = route_start(mission, g, k, location, done, options, out);
  out.budget_j = std::max(0.0, request.replan_basis_j - request.energy_consumed_j);
  out.time_limit_s = options.time_limit_s > 0.0
                         ? options.time_limit_s
                         : std::min(0.1 * mission.planner.time_limit_s, options.max_time_limit_s);
  // Flight mode, in a wind the vehicle measured and the forecast did not hold: the legs are
  // priced, and then flown, in that wind, and what was learned against the forecast's worlds is
  // not applied again.
  const std::optional<protocol::Environment> weather =
      g.mode == protocol::TrajectoryMode::kFlight
          ? detail::replan_weather(mission.environment, request.belief)
          : std::nullopt;
  std::optional<detail::RepricedLegs> repriced;
  RouteStart priced = from;
  if (weather) {
    repriced = detail::reprice_legs(spec.vessel, g, mission.environment, *weather, from.row,
                                    location.local);
    priced.row = repriced->location_row;
  }
  const auto solve_start = std::chrono::steady_clock::now();
  std::vector<int> route;
  if (out.budget_j > 0.0) {
    route = solve_replan(mission, g, repriced ? repriced->problem : g.problem, k, priced, done,
                         request, options, out);
  }
  out.solve_s = detail::seconds_since(solve_start);
  if (route.size() < 2) {
    // Not even the way home fits: go home anyway.
    route = {from.node, 0};
    out.status = protocol::SolveStatus::kInfeasible;
    out.return_home = true;
  }
  const detail::RouteLegs legs{g, &from.row};
  // Flight mode: the new route flown in every scenario from rest at the location, and repaired
  // where the flights break the energy left or the risk bound.
  std::optional<flight::RouteEvaluation> flown;
  int dropped = 0;
  detail::GroupRoute flying;
  if (g.mode == protocol::TrajectoryMode::kFlight) {
    flying.nodes = route;
    flying.from = from.node == solver::ReplanProblem::kLocation
                      ? location.local
                      : g.nodes[static_cast<std::size_t>(from.node)].position;
    // What the launch charge leaves after the energy used (a floor keeps a battery the report
    // says is spent a battery the flights can start from).
    constexpr double kMinStateOfCharge = 0.01;
    flying.state_of_charge = std::clamp(
        (spec.launch_energy_j() - request.energy_consumed_j) / spec.vessel.battery.capacity_j,
        kMinStateOfCharge, 1.0);
    if (request.belief) flying.learned = *request.belief;
    if (weather) {
      flying.weather = weather;
      flying.learned.worlds.clear();
      flying.learned.energy_scale = 1.0;
      flying.learned.energy_scale_std = 0.0;
    }
    const detail::LegCost cost = [&](int a, int b) {
      return repriced ? repriced->cost(a, b) : legs.mean(a, b);
    };
    flown = detail::fly_and_repair(mission, spec, g, flying, out.budget_j, cost, &dropped);
    route = flying.nodes;
  }
  // A vehicle with energy to spare wants more, not another route that carries no more.
  if (request.only_if_more_reward) {
    std::vector<int> kept = {route.front()};
    for (const std::string& id : request.route) {
      if (const int node = g.node_of_task(id); node > 0 && !done.count(node)) kept.push_back(node);
    }
    kept.push_back(0);
    const auto reward = [&](const std::vector<int>& nodes) {
      double sum = 0.0;
      for (int node : nodes) {
        if (node > 0) sum += g.problem.rewards[static_cast<std::size_t>(node)];
      }
      return sum;
    };
    if (reward(kept) >= reward(route)) {
      route = kept;
      out.kept_route = true;
      out.status = protocol::SolveStatus::kFeasible;
      out.return_home = false;
      dropped = 0;
      if (flown) {
        flying.nodes = kept;
        flown = detail::fly(mission, spec, g, flying, mission.planner.route_scenarios, true);
      }
    }
  }
  out.plan = detail::describe_route(mission, spec, route, location, out.budget_j, legs);
  out.plan.replan_basis_j = request.replan_basis_j;
  if (flown) {
    detail::apply_flights(out.plan, *flown,
                          detail::route_limits(mission, spec, flying, out.budget_j), flying, legs);
    out.plan.repairs = dropped;
  }
  out.total_s = detail::seconds_since(start);
  return out;
}

}  // namespace waverley::planner
