#include "waverley/agent/onboard_plan.hpp"

#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/plan.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

Eigen::Vector2d local_point(const protocol::Position& p) {
  return {p.local.east_m, p.local.north_m};
}

}  // namespace

double OnboardPlan::reward() const {
  double sum = 0.0;
  for (const OnboardTask& t : tasks) sum += t.reward;
  return sum;
}

// The plan document's reader (protocol/plan.hpp) leaves alone the fields it does not know: the
// document may grow without breaking vehicles in the field.
OnboardPlan parse_onboard_plan(const nlohmann::json& document) {
  const protocol::JsonReader root(document, "");
  protocol::ObjectReader top = root.object();
  OnboardPlan p;
  p.mission = top.string("mission");
  p.plan_version = static_cast<int>(top.required("plan_version").integer(1, 1'000'000'000));
  const protocol::VehiclePlan v =
      protocol::parse_vehicle_plan(top.required("vehicle").json(), "/vehicle");
  p.vehicle = v.vehicle;
  for (const protocol::PlannedTask& t : v.stops) {
    p.tasks.push_back(
        {t.id, local_point(t.position), t.reward, t.kind == protocol::TaskKind::kHold, t.hold_s});
  }
  for (const protocol::PlannedLeg& l : v.legs) p.legs.push_back({l.mean_j, l.std_j});
  p.start_m = local_point(v.start);
  p.home_m = local_point(v.home);
  p.home_geo = v.home.geo;
  p.energy_mean_j = v.energy_mean_j;
  p.energy_std_j = v.energy_std_j;
  p.replan_basis_j = v.replan_basis_j;
  p.budget_j = v.budget_j;
  p.state_of_charge = v.supervisor.state_of_charge;
  p.checks = v.supervisor.checks;
  p.delta_r = v.supervisor.delta_r;
  p.worlds = v.worlds;
  p.battery_capacity_j = v.supervisor.battery_capacity_j;
  p.battery_capacity_std_j = v.supervisor.battery_capacity_std_j;
  p.limit_voltage_v = v.supervisor.limit_voltage_v;
  p.delta_b = v.supervisor.delta_b;
  p.delta_p = v.supervisor.delta_p;
  p.delta_t = v.supervisor.delta_t;
  p.return_home = v.return_home;
  p.cruise_speed_mps = v.cruise_speed_mps;
  return p;
}

Eigen::Vector3d launch_pose(const OnboardPlan& plan) {
  const Eigen::Vector2d towards =
      (plan.tasks.empty() ? plan.home_m : plan.tasks.front().position_m) - plan.start_m;
  const double psi = towards.norm() > 0.0 ? std::atan2(towards.y(), towards.x()) : 0.0;
  return {plan.start_m.x(), plan.start_m.y(), psi};
}

SupervisorPlan to_supervisor_plan(const OnboardPlan& plan) {
  // Each leg's energy in the route's worlds, where the plan has them: the paper checks' scenario
  // survivals (common random numbers keep the legs' correlation), the belief's worlds.
  const auto leg = [&](std::size_t k) {
    LegBelief b{plan.legs[k].mean_j, plan.legs[k].std_j, {}};
    if (!plan.worlds.empty()) {
      b.scenarios_j.assign(plan.worlds.leg_j[k].begin(), plan.worlds.leg_j[k].end());
    }
    return b;
  };
  SupervisorPlan s;
  for (std::size_t i = 0; i < plan.tasks.size(); ++i) {
    s.tasks.push_back({plan.tasks[i].id, plan.tasks[i].reward, leg(i)});
  }
  s.home_leg = leg(plan.legs.size() - 1);
  s.battery = {plan.battery_capacity_j, plan.battery_capacity_std_j};
  s.worlds = plan.worlds;
  s.budget_j = plan.budget_j;
  return s;
}

protocol::Vessel at_plan_speed(protocol::Vessel vessel, const OnboardPlan& plan) {
  if (plan.cruise_speed_mps > 0.0) vessel.control.cruise_speed_mps = plan.cruise_speed_mps;
  return vessel;
}

}  // namespace waverley::agent
