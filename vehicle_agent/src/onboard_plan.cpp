#include "waverley/agent/onboard_plan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

using protocol::Bound;
using protocol::JsonReader;
using protocol::ObjectReader;

Eigen::Vector2d local_point(ObjectReader& o) {
  return {o.number("x_m", Bound::any()), o.number("y_m", Bound::any())};
}

}  // namespace

double OnboardPlan::reward() const {
  double sum = 0.0;
  for (const OnboardTask& t : tasks) sum += t.reward;
  return sum;
}

// Fields the agent does not use (risk figures, export data) are left alone: the plan document
// may grow without breaking vehicles in the field.
OnboardPlan parse_onboard_plan(const nlohmann::json& document) {
  const JsonReader root(document, "");
  ObjectReader top = root.object();
  OnboardPlan p;
  p.mission = top.string("mission");
  p.plan_version = static_cast<int>(top.required("plan_version").integer(1, 1'000'000'000));
  const JsonReader part = top.required("vehicle");
  ObjectReader v = part.object();
  p.vehicle = v.string("id");
  {
    const JsonReader list = v.required("ordered_tasks");
    for (const JsonReader& item : list.elements()) {
      ObjectReader t = item.object();
      OnboardTask task;
      task.id = t.string("id");
      task.position_m = local_point(t);
      task.reward = t.number("reward", Bound::non_negative());
      task.hold = t.string("kind") == "hold";
      task.hold_s = t.number_or("hold_s", 0.0, Bound::non_negative());
      p.tasks.push_back(std::move(task));
    }
  }
  {
    const JsonReader list = v.required("legs");
    for (const JsonReader& item : list.elements()) {
      ObjectReader l = item.object();
      p.legs.push_back(
          {l.number("mean_j", Bound::non_negative()), l.number("std_j", Bound::non_negative())});
    }
    if (p.legs.size() != p.tasks.size() + 1) {
      list.fail("expected " + std::to_string(p.tasks.size() + 1) + " legs (start, " +
                std::to_string(p.tasks.size()) + " tasks, home), got " +
                std::to_string(p.legs.size()));
    }
  }
  {
    ObjectReader start = v.required("start").object();
    p.start_m = local_point(start);
    ObjectReader home = v.required("home").object();
    p.home_m = local_point(home);
    p.home_geo = {home.number("lat", Bound::closed(-90, 90)),
                  home.number("lon", Bound::closed(-180, 180))};
  }
  p.energy_mean_j = v.number("energy_mean_j", Bound::non_negative());
  p.energy_std_j = v.number("energy_std_j", Bound::non_negative());
  p.replan_basis_j = v.number_or("replan_basis_j", p.energy_mean_j, Bound::non_negative());
  {
    ObjectReader b = v.required("battery").object();
    p.battery_capacity_j = b.number("capacity_j", Bound::positive());
    p.battery_capacity_std_j = b.number("capacity_std_j", Bound::non_negative());
    p.limit_voltage_v = b.number_or("limit_voltage_v", 0.0, Bound::non_negative());
  }
  {
    ObjectReader t = v.required("thresholds").object();
    p.delta_b = t.number("delta_b", Bound::closed(-1e9, 1));
    p.delta_p = t.number("delta_p", Bound::closed(-1e9, 1));
    p.delta_t = t.number("delta_t", Bound::closed(-1e9, 1));
  }
  if (auto r = v.optional("return_home")) p.return_home = r->boolean();
  p.cruise_speed_mps = v.number_or("cruise_speed_mps", 0.0, Bound::closed(0.0, 100.0));
  return p;
}

Eigen::Vector3d launch_pose(const OnboardPlan& plan) {
  const Eigen::Vector2d towards =
      (plan.tasks.empty() ? plan.home_m : plan.tasks.front().position_m) - plan.start_m;
  const double psi = towards.norm() > 0.0 ? std::atan2(towards.y(), towards.x()) : 0.0;
  return {plan.start_m.x(), plan.start_m.y(), psi};
}

SupervisorPlan to_supervisor_plan(const OnboardPlan& plan) {
  SupervisorPlan s;
  for (std::size_t i = 0; i < plan.tasks.size(); ++i) {
    s.tasks.push_back(
        {plan.tasks[i].id, plan.tasks[i].reward, {plan.legs[i].mean_j, plan.legs[i].std_j, {}}});
  }
  s.home_leg = {plan.legs.back().mean_j, plan.legs.back().std_j, {}};
  s.battery = {plan.battery_capacity_j, plan.battery_capacity_std_j};
  return s;
}

}  // namespace waverley::agent
