#include "waverley/planner/plan.hpp"

#include "planner_support.hpp"
#include "route_description.hpp"
#include "route_plan.hpp"

#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/flight_model/mode_matrix.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/solver/risk.hpp"
#include "waverley/solver/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

namespace waverley::planner {
namespace {

constexpr double kSameStartM = 0.01;

struct GroupResult {
  std::vector<VehiclePlan> plans;
  std::vector<std::size_t> visited_tasks;
  protocol::SolveStatus status = protocol::SolveStatus::kFeasible;
  int samples = 0, scenarios = 0;
  double rejected = 0.0;
  PlanTimings timings;
};

// The mission's listed order, dropping tasks until the route fits: each step removes the task
// whose removal saves the most energy per unit of reward lost (a task the route can keep is never
// dropped before one that costs more per reward).
// Task nodes are 1 .. task_end - 1, in the mission's order.
std::vector<int> ordered_route(const solver::Problem& p, int start, int task_end, double budget) {
  std::vector<int> route{start};
  for (int node = 1; node < task_end; ++node) route.push_back(node);
  route.push_back(0);
  auto cost = [&](const std::vector<int>& r) {
    double c = 0.0;
    for (std::size_t k = 0; k + 1 < r.size(); ++k) c += p.Cost(r[k], r[k + 1]);
    return c;
  };
  while (route.size() > 2 && cost(route) > budget) {
    std::size_t best = 1;
    double best_ratio = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k + 1 < route.size(); ++k) {
      const double saving = p.Cost(route[k - 1], route[k]) + p.Cost(route[k], route[k + 1]) -
                            p.Cost(route[k - 1], route[k + 1]);
      const double ratio = saving / std::max(p.rewards[route[k]], 1e-12);
      if (ratio > best_ratio) best_ratio = ratio, best = k;
    }
    route.erase(route.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (cost(route) > budget) route.clear();
  return route;
}

std::shared_ptr<GroupState> build_group_state(const protocol::Mission& mission,
                                              const std::vector<std::size_t>& vehicles,
                                              const std::vector<std::size_t>& tasks,
                                              const PlanProgress& progress,
                                              const PlanBasis& basis = {}) {
  auto state = std::make_shared<GroupState>();
  GroupState& g = *state;
  g.vehicles = vehicles;
  const protocol::Vehicle& lead = mission.vehicles[vehicles.front()];
  // Nodes: home, the tasks, then each vehicle's start when it is not home.
  std::vector<energy::MatrixNode>& nodes = g.nodes;
  nodes.push_back({"home", {0.0, 0.0}, 0.0});
  g.task_of_node.push_back(-1);
  for (std::size_t t : tasks) {
    const protocol::Task& task = mission.tasks[t];
    const double hold = task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0;
    nodes.push_back({task.id, task.position.local, hold});
    g.task_of_node.push_back(static_cast<int>(t));
  }
  g.first_start = static_cast<int>(nodes.size());
  for (std::size_t v : vehicles) {
    const protocol::Vehicle& vehicle = mission.vehicles[v];
    if (protocol::distance_m(vehicle.start.local, {0.0, 0.0}) < kSameStartM) {
      g.start_node.push_back(0);
    } else {
      g.start_node.push_back(static_cast<int>(nodes.size()));
      nodes.push_back({"start:" + vehicle.id, vehicle.start.local, 0.0});
      g.task_of_node.push_back(-1);
    }
  }

  g.mode = mission.planner.mode;
  g.matrix_options = energy::matrix_options(mission.planner);
  std::vector<bool> at_rest(nodes.size(), true);
  for (int i = 1; i < g.first_start; ++i) {
    at_rest[static_cast<std::size_t>(i)] = nodes[static_cast<std::size_t>(i)].hold_s > 0.0;
  }
  const std::size_t lead_index = vehicles.front();
  flight::ModeMatrix built = flight::build_mode_matrix(
      nodes, at_rest, lead, mission, progress,
      lead_index < basis.calibrations.size() ? basis.calibrations[lead_index] : nullptr);
  g.matrix = std::move(built.matrix);
  g.trajectory = built.trajectory;
  g.calibration = std::move(built.calibration);
  const energy::ScenarioMatrix& m = g.matrix;

  const int n = m.size();
  solver::Problem& problem = g.problem;
  problem.num_nodes = n;
  std::vector<double> stddev(static_cast<std::size_t>(n) * n);
  problem.cost.resize(stddev.size());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      problem.cost[static_cast<std::size_t>(i) * n + j] = m.mean(i, j);
      stddev[static_cast<std::size_t>(i) * n + j] = m.stddev(i, j);
    }
  }
  problem.rewards.assign(n, 0.0);
  for (int node = 1; node < g.first_start; ++node) {
    problem.rewards[node] = mission.tasks[g.task_of_node[node]].reward;
  }
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    solver::VehicleSpec spec;
    spec.budget = mission.vehicles[vehicles[k]].budget_j;
    spec.start = g.start_node[k];
    spec.end = 0;
    problem.vehicles.push_back(spec);
  }
  const solver::RiskOptions risk = detail::risk_options(mission.planner.risk);
  if (m.scenarios() > 0) {
    problem.scenarios = std::make_shared<const solver::ScenarioMatrix>(
        solver::ScenarioMatrix::View(n, m.scenarios(), m.scenario_row(0, 0), problem.cost, stddev));
  } else if (risk.mode == solver::RiskMode::kScenarios) {
    throw Error(ErrorCode::kInvalidField, "risk mode \"scenarios\" needs scenarios > 0",
                "/planner/scenarios");
  }
  g.rows = std::make_unique<energy::LegRowBuilder>(nodes, lead.vessel, mission.environment,
                                                   g.trajectory, g.matrix_options);
  return state;
}

// The basis's routes of the group's vehicles as the solver's warm start: each route's tasks
// that are in the group, as nodes.
std::vector<std::vector<int>> initial_routes(const GroupState& g, const PlanBasis& basis) {
  std::vector<std::vector<int>> out;
  for (const std::size_t v : g.vehicles) {
    out.emplace_back();
    if (v >= basis.initial_routes.size()) continue;
    for (const std::string& task : basis.initial_routes[v]) {
      const int node = g.node_of_task(task);
      if (node >= 0) out.back().push_back(node);
    }
  }
  const bool any = std::any_of(out.begin(), out.end(), [](const auto& r) { return !r.empty(); });
  return any ? out : std::vector<std::vector<int>>{};
}

// The solver's routes for the group (or the mission's order for an ordered survey); sets the
// status and the solve time.
std::vector<std::vector<int>> solve_routes(const protocol::Mission& mission, const GroupState& g,
                                           const PlanBasis& basis, GroupResult& out) {
  const solver::Problem& problem = g.problem;
  const auto solve_start = std::chrono::steady_clock::now();
  std::vector<std::vector<int>> routes;
  if (mission.ordered) {
    // The survey order is the operator's: only the first vehicle flies it.
    routes.assign(g.vehicles.size(), {});
    routes[0] = ordered_route(problem, g.start_node[0], g.first_start, problem.vehicles[0].budget);
    out.status = protocol::SolveStatus::kFeasible;
  } else {
    solver::SolverOptions options;
    options.time_limit_seconds = mission.planner.time_limit_s;
    options.seed = mission.planner.seed;
    options.threads = mission.planner.threads;
    options.risk = detail::risk_options(mission.planner.risk);
    options.initial_routes = initial_routes(g, basis);
    options.stagnation_iterations = basis.stagnation_iterations;
    solver::SolveResult result;
    try {
      result = solver::Solve(problem, options);
    } catch (const std::invalid_argument& e) {
      throw Error(ErrorCode::kInvalidField, e.what(), "/planner");
    }
    out.status = detail::plan_status(result.status);
    for (const auto& route : result.routes) routes.push_back(route.nodes);
  }
  out.timings.solve_s = detail::seconds_since(solve_start);
  return routes;
}

double route_reward(const solver::Problem& problem, const std::vector<int>& route) {
  double reward = 0.0;
  for (const int node : route) reward += problem.rewards[static_cast<std::size_t>(node)];
  return reward;
}

// Flight mode: every route flown in every scenario and repaired where the flights break the
// budget or the risk bound; a basis route kept where, flown, it carries more (the matrix can
// misprice what the flights show fits); then the budget the flights leave unused is offered to
// the tasks on no route (not to an ordered survey, whose order is the operator's).
struct FlownRoutes {
  std::vector<std::optional<flight::RouteEvaluation>> flights;
  std::vector<int> dropped;
};

// Vehicle k's route as flown at the mission's start: from its start, with its launch charge.
detail::GroupRoute launch_route(const protocol::Mission& mission, const GroupState& g,
                                std::size_t k, std::vector<int> nodes) {
  detail::GroupRoute route;
  route.nodes = std::move(nodes);
  route.from = g.nodes[static_cast<std::size_t>(g.start_node[k])].position;
  route.mission_start = true;
  route.state_of_charge = mission.vehicles[g.vehicles[k]].state_of_charge;
  return route;
}

// Each basis route that promises more reward than its vehicle's flown one, and shares no task
// with another vehicle's, is flown and repaired too, and kept when it still carries more.
void keep_better_basis_routes(const protocol::Mission& mission, const GroupState& g,
                              const PlanBasis& basis, const detail::LegCost& cost,
                              std::vector<std::vector<int>>& routes, FlownRoutes& out) {
  const solver::Problem& problem = g.problem;
  const std::vector<std::vector<int>> candidates = initial_routes(g, basis);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (candidates[k].empty() ||
        route_reward(problem, candidates[k]) <= route_reward(problem, routes[k])) {
      continue;
    }
    const bool taken = std::any_of(candidates[k].begin(), candidates[k].end(), [&](int node) {
      for (std::size_t other = 0; other < routes.size(); ++other) {
        if (other != k && std::count(routes[other].begin(), routes[other].end(), node) > 0) {
          return true;
        }
      }
      return false;
    });
    if (taken) continue;
    std::vector<int> nodes{g.start_node[k]};
    nodes.insert(nodes.end(), candidates[k].begin(), candidates[k].end());
    nodes.push_back(0);
    detail::GroupRoute route = launch_route(mission, g, k, std::move(nodes));
    int dropped = 0;
    flight::RouteEvaluation flown =
        detail::fly_and_repair(mission, mission.vehicles[g.vehicles[k]], g, route,
                               problem.vehicles[k].budget, cost, &dropped);
    if (route_reward(problem, route.nodes) > route_reward(problem, routes[k])) {
      routes[k] = route.nodes;
      out.flights[k] = std::move(flown);
      out.dropped[k] = dropped;
    }
  }
}

FlownRoutes fly_routes(const protocol::Mission& mission, const GroupState& g,
                       const PlanBasis& basis, std::vector<std::vector<int>>& routes) {
  FlownRoutes out{std::vector<std::optional<flight::RouteEvaluation>>(g.vehicles.size()),
                  std::vector<int>(g.vehicles.size(), 0)};
  if (g.mode != protocol::TrajectoryMode::kFlight) return out;
  const solver::Problem& problem = g.problem;
  const detail::LegCost matrix_cost = [&](int a, int b) { return g.matrix.mean(a, b); };
  for (std::size_t k = 0; k < g.vehicles.size(); ++k) {
    if (routes[k].size() < 2) continue;
    detail::GroupRoute route = launch_route(mission, g, k, routes[k]);
    out.flights[k] =
        detail::fly_and_repair(mission, mission.vehicles[g.vehicles[k]], g, route,
                               problem.vehicles[k].budget, matrix_cost, &out.dropped[k]);
    routes[k] = route.nodes;
  }
  if (mission.ordered) return out;
  keep_better_basis_routes(mission, g, basis, matrix_cost, routes, out);
  std::vector<int> unrouted;
  for (int node = 1; node < g.first_start; ++node) {
    const bool routed = std::any_of(routes.begin(), routes.end(), [&](const auto& r) {
      return std::find(r.begin(), r.end(), node) != r.end();
    });
    if (!routed) unrouted.push_back(node);
  }
  for (std::size_t k = 0; k < g.vehicles.size() && !unrouted.empty(); ++k) {
    if (!out.flights[k]) continue;
    detail::GroupRoute route = launch_route(mission, g, k, routes[k]);
    detail::fill_leftover(mission, mission.vehicles[g.vehicles[k]], g, route,
                          problem.vehicles[k].budget, matrix_cost, unrouted, *out.flights[k]);
    routes[k] = route.nodes;
  }
  return out;
}

GroupResult solve_group(const protocol::Mission& mission, const GroupState& g,
                        const PlanBasis& basis) {
  const energy::ScenarioMatrix& m = g.matrix;
  GroupResult out;
  out.timings.matrix_s = m.timings().total_s;
  out.samples = m.samples();
  out.scenarios = m.scenarios();
  out.rejected = m.normality().fraction_rejected;
  std::vector<std::vector<int>> routes = solve_routes(mission, g, basis, out);
  const auto routes_start = std::chrono::steady_clock::now();
  const FlownRoutes flown = fly_routes(mission, g, basis, routes);
  out.timings.routes_s = detail::seconds_since(routes_start);

  const detail::RouteLegs legs{g};
  for (std::size_t k = 0; k < g.vehicles.size(); ++k) {
    const protocol::Vehicle& vehicle = mission.vehicles[g.vehicles[k]];
    VehiclePlan plan =
        detail::describe_route(mission, vehicle, routes[k], vehicle.start, vehicle.budget_j, legs);
    for (const int node : routes[k]) {
      if (node > 0 && node < g.first_start) {
        out.visited_tasks.push_back(static_cast<std::size_t>(g.task_of_node[node]));
      }
    }
    if (flown.flights[k]) {
      const detail::GroupRoute route = launch_route(mission, g, k, routes[k]);
      detail::apply_flights(plan, *flown.flights[k],
                            detail::route_limits(mission, vehicle, route, plan.budget_j), route,
                            legs);
      plan.repairs = flown.dropped[k];
      plan.replan_basis_j = detail::replan_basis(mission, plan);
    }
    out.plans.push_back(std::move(plan));
  }
  return out;
}

bool same_vessel(const protocol::Vehicle& a, const protocol::Vehicle& b) {
  return a.speed_mps() == b.speed_mps() &&
         protocol::to_json(a.vessel) == protocol::to_json(b.vessel);
}

}  // namespace

std::shared_ptr<PlanState> plan_state_layout(const protocol::Mission& mission) {
  if (mission.vehicles.empty()) {
    throw Error(ErrorCode::kInvalidField, "expected at least one vehicle", "/vehicles");
  }
  auto state = std::make_shared<PlanState>();
  bool uniform = true;
  for (const auto& v : mission.vehicles) uniform = uniform && same_vessel(v, mission.vehicles[0]);
  state->group_of_vehicle.assign(mission.vehicles.size(), 0);
  if (uniform || mission.ordered) {
    state->group_vehicles.emplace_back();
    for (std::size_t v = 0; v < mission.vehicles.size(); ++v) {
      state->group_vehicles[0].push_back(v);
    }
    state->method = mission.ordered ? "ordered" : "top";
  } else {
    for (std::size_t v = 0; v < mission.vehicles.size(); ++v) {
      state->group_vehicles.push_back({v});
      state->group_of_vehicle[v] = static_cast<int>(v);
    }
    state->method = "sequential";
  }
  state->groups.resize(state->group_vehicles.size());
  return state;
}

namespace {

std::vector<std::size_t> all_tasks(const protocol::Mission& mission) {
  std::vector<std::size_t> tasks(mission.tasks.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) tasks[t] = t;
  return tasks;
}

}  // namespace

const GroupState& ensure_group(const protocol::Mission& mission, PlanState& state,
                               std::size_t vehicle, const PlanProgress& progress) {
  if (vehicle >= state.group_of_vehicle.size()) {
    throw Error(ErrorCode::kNotFound, "no vehicle " + std::to_string(vehicle) + " in the plan");
  }
  auto& slot = state.groups[static_cast<std::size_t>(state.group_of_vehicle[vehicle])];
  if (!slot) {
    slot = build_group_state(
        mission, state.group_vehicles[static_cast<std::size_t>(state.group_of_vehicle[vehicle])],
        all_tasks(mission), progress);
  }
  return *slot;
}

std::shared_ptr<PlanState> build_plan_state(const protocol::Mission& mission,
                                            const PlanProgress& progress) {
  auto state = plan_state_layout(mission);
  for (std::size_t g = 0; g < state->groups.size(); ++g) {
    ensure_group(mission, *state, state->group_vehicles[g].front(), progress);
  }
  return state;
}

PlannedMission plan_mission_with_state(const protocol::Mission& mission,
                                       const PlanProgress& progress, const PlanBasis& basis) {
  PlannedMission out;
  out.state = plan_state_layout(mission);
  PlanState& state = *out.state;
  Plan& plan = out.plan;
  plan.mission = mission.name;
  plan.method = state.method;
  for (const protocol::Task& task : mission.tasks) plan.reward_available += task.reward;

  std::vector<bool> visited(mission.tasks.size(), false);
  for (std::size_t g = 0; g < state.groups.size(); ++g) {
    std::vector<std::size_t> tasks;
    for (std::size_t t = 0; t < mission.tasks.size(); ++t) {
      // Sequential: each vehicle plans on what the ones before it left.
      if (!visited[t]) tasks.push_back(t);
    }
    state.groups[g] = build_group_state(mission, state.group_vehicles[g], tasks, progress, basis);
    GroupResult r = solve_group(mission, *state.groups[g], basis);
    for (std::size_t t : r.visited_tasks) visited[t] = true;
    // Groups that end differently make a plan that is feasible, no more.
    plan.status = g == 0 || plan.status == r.status ? r.status : protocol::SolveStatus::kFeasible;
    plan.samples = r.samples;
    plan.scenarios = r.scenarios;
    plan.normality_rejected_fraction = r.rejected;
    plan.timings.matrix_s += r.timings.matrix_s;
    plan.timings.solve_s += r.timings.solve_s;
    plan.timings.routes_s += r.timings.routes_s;
    for (VehiclePlan& v : r.plans) {
      plan.reward += v.reward;
      plan.vehicles.push_back(std::move(v));
    }
  }
  // Vehicles in mission order whatever the grouping.
  std::vector<VehiclePlan> ordered;
  for (const protocol::Vehicle& v : mission.vehicles) {
    for (VehiclePlan& p : plan.vehicles) {
      if (p.vehicle == v.id) ordered.push_back(std::move(p));
    }
  }
  plan.vehicles = std::move(ordered);
  for (std::size_t t = 0; t < mission.tasks.size(); ++t) {
    if (!visited[t]) plan.unassigned.push_back(mission.tasks[t].id);
  }
  return out;
}

Plan plan_mission(const protocol::Mission& mission, const PlanProgress& progress) {
  return plan_mission_with_state(mission, progress).plan;
}

int GroupState::node_of_task(const std::string& id) const {
  for (int node = 1; node < first_start; ++node) {
    if (nodes[static_cast<std::size_t>(node)].id == id) return node;
  }
  return -1;
}

std::size_t GroupState::bytes() const {
  const auto legs = static_cast<std::size_t>(matrix.size()) * matrix.size();
  return matrix.scenario_bytes() + legs * sizeof(double) * 6 +
         (rows ? static_cast<std::size_t>(rows->samples()) * sizeof(energy::SampleModel) : 0);
}

std::size_t PlanState::bytes() const {
  std::size_t total = 0;
  for (const auto& g : groups) total += g ? g->bytes() : 0;
  return total;
}

namespace detail {

solver::RiskOptions risk_options(const protocol::RiskOptions& risk) {
  solver::RiskOptions r;
  r.alpha = risk.alpha;
  switch (risk.mode) {
    case protocol::RiskMode::kExpected:
      r.mode = solver::RiskMode::kExpected;
      break;
    case protocol::RiskMode::kGaussian:
      r.mode = solver::RiskMode::kGaussian;
      break;
    case protocol::RiskMode::kScenarios:
      r.mode = solver::RiskMode::kScenarios;
      break;
  }
  return r;
}

protocol::SolveStatus plan_status(solver::SolveStatus status) {
  switch (status) {
    case solver::SolveStatus::kOptimal:
      return protocol::SolveStatus::kOptimal;
    case solver::SolveStatus::kFeasible:
      return protocol::SolveStatus::kFeasible;
    case solver::SolveStatus::kTimeLimit:
      return protocol::SolveStatus::kTimeLimit;
    case solver::SolveStatus::kInfeasible:
      return protocol::SolveStatus::kInfeasible;
  }
  return protocol::SolveStatus::kFeasible;
}

}  // namespace detail

std::shared_ptr<const flight::FlightCalibration> flight_calibration(const PlanState& state,
                                                                    std::size_t vehicle) {
  if (vehicle >= state.group_of_vehicle.size()) return nullptr;
  const auto& group = state.groups[static_cast<std::size_t>(state.group_of_vehicle[vehicle])];
  return group ? group->calibration : nullptr;
}

}  // namespace waverley::planner
