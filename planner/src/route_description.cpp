#include "route_description.hpp"

#include "waverley/core/normal.hpp"
#include "waverley/solver/replan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace waverley::planner::detail {
namespace {

constexpr int kLocation = solver::ReplanProblem::kLocation;

SupervisorSettings supervisor_settings(const protocol::Mission& mission,
                                       const protocol::Vehicle& vehicle) {
  SupervisorSettings s;
  // H_b: what the battery holds at launch.
  s.battery_capacity_j = vehicle.launch_energy_j();
  s.battery_capacity_std_j = vehicle.launch_energy_std_j();
  s.limit_voltage_v = vehicle.vessel.battery.limit_voltage_v;
  s.state_of_charge = vehicle.state_of_charge;
  s.checks = mission.planner.checks;
  s.delta_b = mission.planner.delta_b;
  s.delta_p = mission.planner.delta_p;
  s.delta_t = mission.planner.delta_t;
  s.delta_r = mission.planner.delta_r;
  return s;
}

PlannedTask planned_task(const protocol::Task& task) {
  return {task.id, task.position, task.reward, task.kind,
          task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0};
}

}  // namespace

double replan_basis(const protocol::Mission& mission, const VehiclePlan& plan) {
  return mission.planner.checks == protocol::SupervisorChecks::kBelief ? plan.budget_j
                                                                       : plan.energy_mean_j;
}

double RouteLegs::mean(int a, int b) const {
  return a == kLocation ? location_row->mean_j[static_cast<std::size_t>(b)]
                        : group.matrix.mean(a, b);
}

double RouteLegs::stddev(int a, int b) const {
  return a == kLocation ? location_row->std_j[static_cast<std::size_t>(b)]
                        : group.matrix.stddev(a, b);
}

const float* RouteLegs::samples(int a, int b) const {
  return a == kLocation ? location_row->scenario_row(b) : group.matrix.scenario_row(a, b);
}

std::string RouteLegs::node_id(int node) const {
  return node == kLocation ? "location" : group.nodes[static_cast<std::size_t>(node)].id;
}

VehiclePlan describe_route(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                           const std::vector<int>& route, const protocol::Position& start,
                           double budget_j, const RouteLegs& legs) {
  const GroupState& g = legs.group;
  const int ns = g.matrix.scenarios();
  VehiclePlan plan;
  plan.vehicle = vehicle.id;
  plan.budget_j = budget_j;
  plan.start = start;
  plan.home = {mission.home_geo, {0.0, 0.0}};
  plan.supervisor = supervisor_settings(mission, vehicle);
  plan.cruise_speed_mps = vehicle.speed_mps();
  double variance = 0.0;
  std::vector<double> sums(static_cast<std::size_t>(ns), 0.0);
  for (std::size_t r = 0; r + 1 < route.size(); ++r) {
    const int a = route[r], b = route[r + 1];
    plan.legs.push_back(
        PlannedLeg::of(legs.node_id(a), legs.node_id(b), legs.mean(a, b), legs.stddev(a, b)));
    plan.energy_mean_j += legs.mean(a, b);
    variance += legs.stddev(a, b) * legs.stddev(a, b);
    const float* samples = legs.samples(a, b);
    for (int s = 0; s < ns; ++s) sums[static_cast<std::size_t>(s)] += samples[s];
    if (b > 0 && b < g.first_start) {
      const protocol::Task& task =
          mission.tasks[static_cast<std::size_t>(g.task_of_node[static_cast<std::size_t>(b)])];
      plan.tasks.push_back(task.id);
      plan.stops.push_back(planned_task(task));
      plan.reward += task.reward;
    }
  }
  plan.energy_std_j = std::sqrt(variance);
  plan.replan_basis_j = replan_basis(mission, plan);
  if (route.empty()) return plan;
  plan.p_exceed_gaussian =
      plan.energy_std_j > 0.0
          ? core::normal_survival((budget_j - plan.energy_mean_j) / plan.energy_std_j)
          : (plan.energy_mean_j > budget_j ? 1.0 : 0.0);
  if (ns > 0) {
    const auto over =
        std::count_if(sums.begin(), sums.end(), [&](double e) { return e > budget_j; });
    plan.p_exceed_scenarios = static_cast<double>(over) / ns;
  } else {
    plan.p_exceed_scenarios = std::numeric_limits<double>::quiet_NaN();
  }
  return plan;
}

}  // namespace waverley::planner::detail
