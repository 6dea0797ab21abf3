#include "waverley/planner/plan.hpp"

#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/solver/risk.hpp"
#include "waverley/solver/solver.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace waverley::planner {
namespace {

constexpr double kSameStartM = 0.01;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

// One solve: some vehicles that share a vessel and speed, on the matrix of home, the given tasks
// and those vehicles' start points.
struct Group {
  std::vector<std::size_t> vehicles;  // indices into mission.vehicles
  std::vector<std::size_t> tasks;     // indices into mission.tasks
};

struct GroupResult {
  std::vector<VehiclePlan> plans;
  std::vector<std::size_t> visited_tasks;
  std::string status;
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

GroupResult solve_group(const protocol::Mission& mission, const Group& group,
                        const PlanProgress& progress) {
  const protocol::Vehicle& lead = mission.vehicles[group.vehicles.front()];
  // Nodes: home, the tasks, then each vehicle's start when it is not home.
  std::vector<energy::MatrixNode> nodes{{"home", {0.0, 0.0}, 0.0}};
  std::vector<std::size_t> task_of_node{0};
  for (std::size_t t : group.tasks) {
    const protocol::Task& task = mission.tasks[t];
    const double hold = task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0;
    nodes.push_back({task.id, task.position.local, hold});
    task_of_node.push_back(t);
  }
  const int first_start = static_cast<int>(nodes.size());
  std::vector<int> start_node;
  for (std::size_t v : group.vehicles) {
    const protocol::Vehicle& vehicle = mission.vehicles[v];
    if (protocol::distance_m(vehicle.start.local, {0.0, 0.0}) < kSameStartM) {
      start_node.push_back(0);
    } else {
      start_node.push_back(static_cast<int>(nodes.size()));
      nodes.push_back({"start:" + vehicle.id, vehicle.start.local, 0.0});
    }
  }

  const auto matrix_start = std::chrono::steady_clock::now();
  const energy::TrajectoryOptions trajectory =
      energy::TrajectoryOptions::from(lead.vessel, lead.speed_mps(), mission.planner);
  const energy::ScenarioMatrix m =
      energy::build_scenario_matrix(nodes, lead.vessel, mission.environment, trajectory,
                                    energy::matrix_options(mission.planner), progress);
  GroupResult out;
  out.timings.matrix_s = seconds_since(matrix_start);
  out.samples = m.samples();
  out.scenarios = m.scenarios();
  out.rejected = m.normality().fraction_rejected;

  const int n = m.size();
  solver::Problem problem;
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
  for (int node = 1; node < first_start; ++node) {
    problem.rewards[node] = mission.tasks[task_of_node[node]].reward;
  }
  for (std::size_t k = 0; k < group.vehicles.size(); ++k) {
    solver::VehicleSpec spec;
    spec.budget = mission.vehicles[group.vehicles[k]].budget_j;
    spec.start = start_node[k];
    spec.end = 0;
    problem.vehicles.push_back(spec);
  }
  const solver::RiskOptions risk = risk_options(mission.planner.risk);
  std::shared_ptr<const solver::ScenarioMatrix> scenarios;
  if (m.scenarios() > 0) {
    scenarios = std::make_shared<const solver::ScenarioMatrix>(
        solver::ScenarioMatrix::View(n, m.scenarios(), m.scenario_row(0, 0), problem.cost, stddev));
    problem.scenarios = scenarios;
  } else if (risk.mode == solver::RiskMode::kScenarios) {
    throw Error(ErrorCode::kInvalidField, "risk mode \"scenarios\" needs scenarios > 0",
                "/planner/scenarios");
  }

  const auto solve_start = std::chrono::steady_clock::now();
  std::vector<std::vector<int>> routes;
  if (mission.ordered) {
    // The survey order is the operator's: only the first vehicle flies it.
    routes.assign(group.vehicles.size(), {});
    routes[0] = ordered_route(problem, start_node[0], first_start, problem.vehicles[0].budget);
    out.status = "feasible";
  } else {
    solver::SolverOptions options;
    options.time_limit_seconds = mission.planner.time_limit_s;
    options.seed = mission.planner.seed;
    options.threads = mission.planner.threads;
    options.risk = risk;
    solver::SolveResult result;
    try {
      result = solver::Solve(problem, options);
    } catch (const std::invalid_argument& e) {
      throw Error(ErrorCode::kInvalidField, e.what(), "/planner");
    }
    out.status = solver::StatusName(result.status);
    for (const auto& route : result.routes) routes.push_back(route.nodes);
  }
  out.timings.solve_s = seconds_since(solve_start);

  for (std::size_t k = 0; k < group.vehicles.size(); ++k) {
    const protocol::Vehicle& vehicle = mission.vehicles[group.vehicles[k]];
    VehiclePlan plan;
    plan.vehicle = vehicle.id;
    plan.budget_j = vehicle.budget_j;
    const std::vector<int>& route = routes[k];
    double variance = 0.0;
    for (std::size_t r = 0; r + 1 < route.size(); ++r) {
      const int a = route[r], b = route[r + 1];
      plan.legs.push_back({nodes[a].id, nodes[b].id, m.mean(a, b), m.stddev(a, b)});
      plan.energy_mean_j += m.mean(a, b);
      variance += m.stddev(a, b) * m.stddev(a, b);
      if (b > 0 && b < first_start) {
        plan.tasks.push_back(nodes[b].id);
        plan.reward += problem.rewards[b];
        out.visited_tasks.push_back(task_of_node[b]);
      }
    }
    plan.energy_std_j = std::sqrt(variance);
    if (!route.empty()) {
      if (scenarios) {
        const solver::RouteRisk r = solver::EvaluateRouteRisk(*scenarios, route, plan.budget_j);
        plan.p_exceed_gaussian = r.p_exceed_gaussian;
        plan.p_exceed_scenarios = r.p_exceed_scenarios;
      } else {
        plan.p_exceed_gaussian =
            plan.energy_std_j > 0.0
                ? solver::NormalSurvival((plan.budget_j - plan.energy_mean_j) / plan.energy_std_j)
                : (plan.energy_mean_j > plan.budget_j ? 1.0 : 0.0);
        plan.p_exceed_scenarios = std::numeric_limits<double>::quiet_NaN();
      }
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

Plan plan_mission(const protocol::Mission& mission, const PlanProgress& progress) {
  if (mission.vehicles.empty()) {
    throw Error(ErrorCode::kInvalidField, "expected at least one vehicle", "/vehicles");
  }
  Plan plan;
  plan.mission = mission.name;
  for (const protocol::Task& task : mission.tasks) plan.reward_available += task.reward;

  std::vector<std::size_t> all_tasks(mission.tasks.size());
  for (std::size_t t = 0; t < all_tasks.size(); ++t) all_tasks[t] = t;
  bool uniform = true;
  for (const auto& v : mission.vehicles) uniform = uniform && same_vessel(v, mission.vehicles[0]);

  std::vector<Group> groups;
  if (uniform || mission.ordered) {
    Group g{{}, all_tasks};
    for (std::size_t v = 0; v < mission.vehicles.size(); ++v) g.vehicles.push_back(v);
    groups.push_back(g);
    plan.method = mission.ordered ? "ordered" : "top";
  } else {
    for (std::size_t v = 0; v < mission.vehicles.size(); ++v) groups.push_back({{v}, {}});
    plan.method = "sequential";
  }

  std::vector<bool> visited(mission.tasks.size(), false);
  for (Group& group : groups) {
    if (plan.method == "sequential") {
      for (std::size_t t : all_tasks) {
        if (!visited[t]) group.tasks.push_back(t);
      }
    }
    GroupResult r = solve_group(mission, group, progress);
    for (std::size_t t : r.visited_tasks) visited[t] = true;
    plan.status = plan.status.empty() || plan.status == r.status ? r.status : "feasible";
    plan.samples = r.samples;
    plan.scenarios = r.scenarios;
    plan.normality_rejected_fraction = r.rejected;
    plan.timings.matrix_s += r.timings.matrix_s;
    plan.timings.solve_s += r.timings.solve_s;
    for (VehiclePlan& v : r.plans) {
      plan.reward += v.reward;
      plan.vehicles.push_back(std::move(v));
    }
  }
  for (std::size_t t = 0; t < mission.tasks.size(); ++t) {
    if (!visited[t]) plan.unassigned.push_back(mission.tasks[t].id);
  }
  return plan;
}

namespace {
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }
}  // namespace

nlohmann::json to_json(const Plan& plan) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehiclePlan& v : plan.vehicles) {
    nlohmann::json legs = nlohmann::json::array();
    for (const PlannedLeg& leg : v.legs) {
      legs.push_back(
          {{"from", leg.from}, {"to", leg.to}, {"mean_j", leg.mean_j}, {"std_j", leg.std_j}});
    }
    vehicles.push_back({{"id", v.vehicle},
                        {"budget_j", v.budget_j},
                        {"tasks", v.tasks},
                        {"reward", v.reward},
                        {"energy_mean_j", v.energy_mean_j},
                        {"energy_std_j", v.energy_std_j},
                        {"p_exceed_gaussian", number_or_null(v.p_exceed_gaussian)},
                        {"p_exceed_scenarios", number_or_null(v.p_exceed_scenarios)},
                        {"legs", legs}});
  }
  return {{"mission", plan.mission},
          {"status", plan.status},
          {"method", plan.method},
          {"reward", plan.reward},
          {"reward_available", plan.reward_available},
          {"vehicles", vehicles},
          {"unassigned", plan.unassigned},
          {"matrix",
           {{"samples", plan.samples},
            {"scenarios", plan.scenarios},
            {"normality_rejected_fraction", plan.normality_rejected_fraction}}},
          {"timings", {{"matrix_s", plan.timings.matrix_s}, {"solve_s", plan.timings.solve_s}}}};
}

}  // namespace waverley::planner
