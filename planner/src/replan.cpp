#include "waverley/planner/replan.hpp"

#include "planner_support.hpp"
#include "route_plan.hpp"

#include "waverley/protocol/error.hpp"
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

}  // namespace

ReplanOutcome replan_vehicle(const protocol::Mission& mission, PlanState& state,
                             const ReplanRequest& request, const ReplanOptions& options) {
  const auto start = std::chrono::steady_clock::now();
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
  const energy::ScenarioMatrix& m = g.matrix;
  const int n = m.size();
  const int ns = m.scenarios();

  ReplanOutcome out;
  const protocol::LocalFrame frame(mission.home_geo);
  protocol::Position location;
  if (request.location_geo) {
    location.geo = *request.location_geo;
    location.local = frame.to_local(location.geo);
  } else {
    location.local = request.location_local;
    location.geo = frame.to_latlon(location.local);
  }

  // Nodes that are no longer this vehicle's to visit.
  std::set<int> done;  // completed or skipped, or someone else's
  for (const auto* list : {&request.completed, &request.skipped, &request.unavailable}) {
    for (const std::string& id : *list) {
      if (const int node = g.node_of_task(id); node > 0) done.insert(node);
    }
  }

  // At a node whose row the matrix already has: home, the vehicle's start, or a task it is done
  // with (at a task still to do, its row would drop it: simulate instead).
  int location_node = -1;
  double nearest = options.at_node_radius_m;
  for (int node = 0; node < n; ++node) {
    const bool usable = node == 0 || node == g.start_node[k] || done.count(node) > 0;
    const double d =
        protocol::distance_m(location.local, g.nodes[static_cast<std::size_t>(node)].position);
    if (usable && d <= nearest) nearest = d, location_node = node;
  }
  energy::LegRow row;
  if (location_node < 0) {
    row = g.rows->row(location.local);
    if (g.turns) {  // flight mode: the row's legs flown from rest at the location
      flight::scale_row_to_flights(row, location.local, g.nodes, spec.vessel, mission.environment,
                                   g.trajectory, *g.turns, {});
    }
    out.row_samples = row.samples;
    out.row_s = row.seconds;
  } else {
    out.at_node = g.nodes[static_cast<std::size_t>(location_node)].id;
  }
  // Legs as the new route sees them: from the location (row or matrix row) or between nodes.
  const auto leg_mean = [&](int a, int b) {
    return a == solver::ReplanProblem::kLocation ? row.mean_j[static_cast<std::size_t>(b)]
                                                 : m.mean(a, b);
  };
  const auto leg_std = [&](int a, int b) {
    return a == solver::ReplanProblem::kLocation ? row.std_j[static_cast<std::size_t>(b)]
                                                 : m.stddev(a, b);
  };
  const auto leg_samples = [&](int a, int b) {
    return a == solver::ReplanProblem::kLocation ? row.scenario_row(b) : m.scenario_row(a, b);
  };

  out.budget_j = std::max(0.0, request.replan_basis_j - request.energy_consumed_j);
  out.time_limit_s = options.time_limit_s > 0.0
                         ? options.time_limit_s
                         : std::min(0.1 * mission.planner.time_limit_s, options.max_time_limit_s);

  std::vector<int> route;  // in group nodes, location = kLocation
  const int from = location_node >= 0 ? location_node : solver::ReplanProblem::kLocation;
  const auto solve_start = std::chrono::steady_clock::now();
  if (out.budget_j > 0.0) {
    solver::ReplanRequest r;
    r.vehicle = static_cast<int>(k);
    r.completed.assign(done.begin(), done.end());
    r.location_node = location_node;
    if (location_node < 0) {
      r.location_cost = row.mean_j;
      if (ns > 0) r.location_samples = row.scenarios_j;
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
    solver_options.threads = std::max(1, options.solver_threads);
    solver_options.risk = detail::risk_options(mission.planner.risk);
    solver::ReplanResult result;
    try {
      result = solver::Replan(g.problem, routes, r, solver_options);
    } catch (const std::invalid_argument& e) {
      throw Error(ErrorCode::kInvalidField, std::string("replan: ") + e.what());
    }
    out.status = solver::StatusName(result.result.status);
    route = result.route_original;
  }
  out.solve_s = detail::seconds_since(solve_start);
  if (route.size() < 2) {
    // Not even the way home fits: go home anyway.
    route = {from, 0};
    out.status = "infeasible";
    out.return_home = true;
  }
  // Flight mode: the new route flown in every scenario from rest at the location, and repaired
  // where the flights break the energy left or the risk bound.
  std::optional<flight::RouteEvaluation> flown;
  int dropped = 0;
  if (g.mode == protocol::TrajectoryMode::kFlight) {
    detail::GroupRoute flying{route, from == solver::ReplanProblem::kLocation
                                         ? location.local
                                         : g.nodes[static_cast<std::size_t>(from)].position};
    flown = detail::fly_and_repair(mission, spec, g, flying, out.budget_j, leg_mean, &dropped);
    route = flying.nodes;
  }

  VehiclePlan& plan = out.plan;
  plan.vehicle = spec.id;
  plan.budget_j = out.budget_j;
  plan.start = location;
  plan.home = {mission.home_geo, {0.0, 0.0}};
  plan.supervisor.battery_capacity_j = spec.vessel.battery.capacity_j;
  plan.supervisor.battery_capacity_std_j = spec.vessel.battery.capacity_std_j;
  plan.supervisor.limit_voltage_v = spec.vessel.battery.limit_voltage_v;
  plan.supervisor.delta_b = mission.planner.delta_b;
  plan.supervisor.delta_p = mission.planner.delta_p;
  plan.supervisor.delta_t = mission.planner.delta_t;
  plan.replan_basis_j = request.replan_basis_j;
  double variance = 0.0;
  std::vector<double> sums(static_cast<std::size_t>(ns), 0.0);
  for (std::size_t r = 0; r + 1 < route.size(); ++r) {
    const int a = route[r], b = route[r + 1];
    if (a == b) continue;  // at home already: no leg
    const std::string from_id = a == solver::ReplanProblem::kLocation
                                    ? "location"
                                    : g.nodes[static_cast<std::size_t>(a)].id;
    plan.legs.push_back(PlannedLeg::of(from_id, g.nodes[static_cast<std::size_t>(b)].id,
                                       leg_mean(a, b), leg_std(a, b)));
    plan.energy_mean_j += leg_mean(a, b);
    variance += leg_std(a, b) * leg_std(a, b);
    const float* samples = leg_samples(a, b);
    for (int s = 0; s < ns; ++s) sums[static_cast<std::size_t>(s)] += samples[s];
    if (b > 0 && b < g.first_start) {
      const protocol::Task& task =
          mission.tasks[static_cast<std::size_t>(g.task_of_node[static_cast<std::size_t>(b)])];
      plan.tasks.push_back(task.id);
      plan.stops.push_back({task.id, task.position, task.reward, task.kind,
                            task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0});
      plan.reward += task.reward;
    }
  }
  plan.energy_std_j = std::sqrt(variance);
  plan.p_exceed_gaussian =
      plan.energy_std_j > 0.0
          ? solver::NormalSurvival((out.budget_j - plan.energy_mean_j) / plan.energy_std_j)
          : (plan.energy_mean_j > out.budget_j ? 1.0 : 0.0);
  if (ns > 0) {
    const auto over =
        std::count_if(sums.begin(), sums.end(), [&](double e) { return e > out.budget_j; });
    plan.p_exceed_scenarios = static_cast<double>(over) / ns;
  } else {
    plan.p_exceed_scenarios = std::numeric_limits<double>::quiet_NaN();
  }
  plan.cruise_speed_mps = spec.speed_mps();
  if (flown) {
    detail::apply_flights(plan, *flown, out.budget_j);
    plan.repairs = dropped;
  }
  out.total_s = detail::seconds_since(start);
  return out;
}

}  // namespace waverley::planner
