#include "waverley/planner/replan.hpp"
#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <set>

namespace waverley::planner {
namespace {

std::size_t part_index(const protocol::Plan& plan, const std::string& vehicle) {
  const auto part =
      std::find_if(plan.vehicles.begin(), plan.vehicles.end(),
                   [&](const protocol::VehiclePlan& v) { return v.vehicle == vehicle; });
  if (part == plan.vehicles.end()) {
    throw Error(ErrorCode::kNotFound, "the plan has no vehicle " + vehicle);
  }
  return static_cast<std::size_t>(part - plan.vehicles.begin());
}

void check_version(const protocol::VehiclePlan& part, int reported, int latest) {
  if (reported >= part.route_version && reported <= latest) return;
  throw Error(
      ErrorCode::kConflict,
      "plan_version " + std::to_string(reported) +
          (reported > latest ? " does not exist"
                             : " is stale: the route of " + part.vehicle + " changed in version " +
                                   std::to_string(part.route_version)) +
          "; the current plan version is " + std::to_string(latest),
      "/plan_version");
}

}  // namespace

PreparedReplan prepare_replan(const protocol::Mission& mission, PlanState& state,
                              const protocol::Plan& plan, int latest_version,
                              const std::string& vehicle, const protocol::ReplanRequest& report,
                              const ReplanOptions& options) {
  PreparedReplan out;
  out.vehicle = part_index(plan, vehicle);
  const protocol::VehiclePlan& current = plan.vehicles[out.vehicle];
  check_version(current, report.plan_version, latest_version);
  ReplanRequest& r = out.request;
  r.vehicle = vehicle;
  r.route = current.tasks;
  r.completed = report.completed;
  r.skipped = report.skipped;
  // Other vehicles' tasks stay out of this route: those on their routes and those they did.
  for (const protocol::VehiclePlan& other : plan.vehicles) {
    if (other.vehicle == vehicle) continue;
    for (const auto* list : {&other.tasks, &other.completed}) {
      r.unavailable.insert(r.unavailable.end(), list->begin(), list->end());
    }
  }
  r.location_geo = report.location_geo;
  r.location_local = report.location_local;
  r.energy_consumed_j = report.energy_consumed_j;
  r.belief = report.belief;
  r.only_if_more_reward = report.reason == protocol::ReplanReason::kSpare;
  r.replan_basis_j = current.replan_basis_j;
  out.outcome = replan_vehicle(mission, state, r, options);

  out.part = out.outcome.plan;
  out.part.replanned = true;
  out.part.completed = report.completed;
  out.part.skipped = report.skipped;
  out.part.task_energies_j = current.task_energies_j;  // measured ones kept, new ones added
  for (const auto& [task, joules] : report.task_energies_j) out.part.task_energies_j[task] = joules;
  out.part.return_home = out.outcome.return_home;
  out.part.replan_status = out.outcome.status;
  return out;
}

void apply_replan(const protocol::Mission& mission, protocol::Plan& plan,
                  const PreparedReplan& replan, int version) {
  protocol::VehiclePlan& part = plan.vehicles[replan.vehicle];
  part = replan.part;
  part.route_version = version;
  std::set<std::string> held;
  plan.reward = 0.0;
  for (const protocol::VehiclePlan& v : plan.vehicles) {
    held.insert(v.tasks.begin(), v.tasks.end());
    held.insert(v.completed.begin(), v.completed.end());
    plan.reward += v.reward;
  }
  plan.unassigned.clear();
  for (const protocol::Task& t : mission.tasks) {
    if (!held.count(t.id)) plan.unassigned.push_back(t.id);
  }
}

protocol::ReplanSummary replan_summary(const PreparedReplan& replan, const std::string& request_id,
                                       double total_s) {
  const ReplanOutcome& o = replan.outcome;
  protocol::ReplanSummary s;
  s.request_id = request_id;
  s.budget_j = o.budget_j;
  s.energy_consumed_j = replan.request.energy_consumed_j;
  s.replan_basis_j = replan.request.replan_basis_j;
  s.status = o.status;
  s.return_home = o.return_home;
  s.at_node = o.at_node;
  s.row_samples = o.row_samples;
  s.row_s = o.row_s;
  s.solve_s = o.solve_s;
  s.time_limit_s = o.time_limit_s;
  s.total_s = total_s;
  s.kept_route = o.kept_route;
  return s;
}

}  // namespace waverley::planner
