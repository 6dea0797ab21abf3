// The plan document's reader: the inverse of plan_writer.cpp. Lenient about keys it does not
// know (a newer server's plan must not break an older vehicle), strict about the ones it reads.
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/plan.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <utility>

namespace waverley::protocol {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number, or NaN for null (risk figures and quantiles that were not computed).
double number_or_nan(ObjectReader& o, std::string_view key) {
  const auto v = o.optional(key);
  if (!v || v->json().is_null()) return kNaN;
  return v->number();
}

double non_negative_or_nan(ObjectReader& o, std::string_view key) {
  const auto v = o.optional(key);
  if (!v || v->json().is_null()) return kNaN;
  return v->number(Bound::non_negative());
}

Position position(const JsonReader& r) {
  ObjectReader o = r.object();
  Position p;
  p.geo = {o.number("lat", Bound::closed(-90, 90)), o.number("lon", Bound::closed(-180, 180))};
  p.local = {o.number("x_m"), o.number("y_m")};
  return p;
}

std::vector<std::string> strings(ObjectReader& o, std::string_view key) {
  std::vector<std::string> out;
  if (auto list = o.optional(key)) {
    for (const JsonReader& item : list->elements()) out.push_back(item.string());
  }
  return out;
}

PlannedTask planned_task(const JsonReader& r) {
  ObjectReader o = r.object();
  PlannedTask t;
  t.id = o.string("id");
  t.position = position(r);
  t.reward = o.number("reward", Bound::non_negative());
  t.kind = o.required("kind").named<TaskKind>();
  t.hold_s = o.number_or("hold_s", 0.0, Bound::non_negative());
  return t;
}

PlannedLeg planned_leg(const JsonReader& r) {
  ObjectReader o = r.object();
  PlannedLeg leg =
      PlannedLeg::of(o.string("from"), o.string("to"), o.number("mean_j", Bound::non_negative()),
                     o.number("std_j", Bound::non_negative()));
  leg.p05_j = number_or_nan(o, "p05_j");
  leg.p50_j = number_or_nan(o, "p50_j");
  leg.p95_j = number_or_nan(o, "p95_j");
  return leg;
}

void read_energy(ObjectReader& v, VehiclePlan& p) {
  const auto energy = v.optional("energy");
  if (!energy) return;
  ObjectReader e = energy->object();
  p.evaluation = e.required("evaluation").string();
  p.route_scenarios = static_cast<int>(e.required("route_scenarios").integer(0, 1'000'000'000));
  p.repairs = static_cast<int>(e.required("repairs").integer(0, 1'000'000'000));
  p.energy_p05_j = number_or_nan(e, "p05_j");
  p.energy_p50_j = number_or_nan(e, "p50_j");
  p.energy_p95_j = number_or_nan(e, "p95_j");
  p.duration_mean_s = number_or_nan(e, "duration_mean_s");
}

void read_supervisor(ObjectReader& v, SupervisorSettings& s) {
  ObjectReader b = v.required("battery").object();
  s.battery_capacity_j = b.number("capacity_j", Bound::positive());
  s.battery_capacity_std_j = b.number("capacity_std_j", Bound::non_negative());
  s.limit_voltage_v = b.number_or("limit_voltage_v", 0.0);
  s.state_of_charge = b.number_or("state_of_charge", 1.0, Bound::open_closed(0.0, 1.0));
  s.usable_j = non_negative_or_nan(b, "usable_j");
  s.usable_std_j = non_negative_or_nan(b, "usable_std_j");
  ObjectReader t = v.required("thresholds").object();
  if (auto checks = t.optional("checks")) s.checks = checks->named<SupervisorChecks>();
  s.delta_b = t.number("delta_b", Bound::at_most(1));
  s.delta_p = t.number("delta_p", Bound::at_most(1));
  s.delta_t = t.number("delta_t", Bound::at_most(1));
  // An older document has no delta_r: the belief's safe-return check at the planner's default.
  s.delta_r = t.number_or("delta_r", PlannerOptions{}.delta_r, Bound::at_most(1));
}

// One array per world, each value finite and >= 0.
std::vector<double> per_world(ObjectReader& o, std::string_view key, std::size_t worlds,
                              const Bound& bound) {
  const JsonReader r = o.required(key);
  if (r.array_size() != worlds) {
    r.fail("expected " + std::to_string(worlds) + " values, one per world, got " +
           std::to_string(r.array_size()));
  }
  return r.numbers(bound);
}

// The worlds' arrays must agree with each other and with the route: the onboard belief weighs
// them against what the vehicle measures, so a plan whose worlds are inconsistent is refused.
void read_worlds(ObjectReader& v, VehiclePlan& p) {
  const auto worlds = v.optional("worlds");
  if (!worlds) return;
  ObjectReader w = worlds->object();
  const JsonReader index = w.required("index");
  std::set<std::int64_t> seen;
  for (const JsonReader& i : index.elements()) {
    const std::int64_t world = i.integer(0, 1'000'000);
    if (!seen.insert(world).second) i.fail("world " + std::to_string(world) + " listed twice");
    p.worlds.index.push_back(static_cast<int>(world));
  }
  if (p.worlds.index.empty()) index.fail("expected at least one world");
  const std::size_t n = p.worlds.index.size();
  p.worlds.wind_east_mps = per_world(w, "wind_east_mps", n, Bound::closed(-100.0, 100.0));
  p.worlds.wind_north_mps = per_world(w, "wind_north_mps", n, Bound::closed(-100.0, 100.0));
  const JsonReader legs = w.required("legs");
  if (legs.array_size() != p.legs.size()) {
    legs.fail("expected " + std::to_string(p.legs.size()) +
              " legs, one per leg of the route, got " + std::to_string(legs.array_size()));
  }
  for (const JsonReader& leg : legs.elements()) {
    ObjectReader l = leg.object();
    p.worlds.leg_j.push_back(per_world(l, "energy_j", n, Bound::non_negative()));
    p.worlds.leg_s.push_back(per_world(l, "duration_s", n, Bound::non_negative()));
    p.worlds.home_j.push_back(per_world(l, "home_j", n, Bound::non_negative()));
    l.finish();
  }
  w.finish();
}

void read_replan(ObjectReader& v, VehiclePlan& p) {
  if (auto r = v.optional("return_home")) p.return_home = r->boolean();
  p.replanned = v.has("replan_status");
  if (!p.replanned) return;
  p.replan_status = v.required("replan_status").named<SolveStatus>();
  p.completed = strings(v, "completed");
  p.skipped = strings(v, "skipped");
  if (auto energies = v.optional("task_energies_j")) {
    const ObjectReader e = energies->object();
    for (const auto& [id, value] : energies->json().items()) {
      p.task_energies_j[id] = JsonReader(value, e.field_path(id)).number(Bound::non_negative());
    }
  }
  if (auto r = v.optional("route_version")) {
    p.route_version = static_cast<int>(r->integer(0, 1'000'000'000));
  }
}

}  // namespace

VehiclePlan parse_vehicle_plan(const nlohmann::json& vehicle, const std::string& path) {
  const JsonReader root(vehicle, path);
  ObjectReader v = root.object();
  VehiclePlan p;
  p.vehicle = v.string("id");
  p.budget_j = v.number("budget_j", Bound::non_negative());
  for (const JsonReader& t : v.required("ordered_tasks").elements()) {
    p.stops.push_back(planned_task(t));
  }
  const JsonReader tasks = v.required("tasks");
  for (const JsonReader& t : tasks.elements()) p.tasks.push_back(t.string());
  const bool same =
      p.tasks.size() == p.stops.size() &&
      std::equal(p.tasks.begin(), p.tasks.end(), p.stops.begin(),
                 [](const std::string& id, const PlannedTask& t) { return id == t.id; });
  if (!same) tasks.fail("expected the ids of ordered_tasks, in their order");
  const JsonReader legs = v.required("legs");
  for (const JsonReader& l : legs.elements()) p.legs.push_back(planned_leg(l));
  if (p.legs.size() != p.stops.size() + 1) {
    legs.fail("expected " + std::to_string(p.stops.size() + 1) + " legs (start, " +
              std::to_string(p.stops.size()) + " tasks, home), got " +
              std::to_string(p.legs.size()));
  }
  p.start = position(v.required("start"));
  p.home = position(v.required("home"));
  read_supervisor(v, p.supervisor);
  p.reward = v.number("reward", Bound::non_negative());
  p.energy_mean_j = v.number("energy_mean_j", Bound::non_negative());
  p.energy_std_j = v.number("energy_std_j", Bound::non_negative());
  p.p_exceed_gaussian = number_or_nan(v, "p_exceed_gaussian");
  p.p_exceed_scenarios = number_or_nan(v, "p_exceed_scenarios");
  p.p_run_out = number_or_nan(v, "p_run_out");
  p.replan_basis_j = v.number_or("replan_basis_j", p.energy_mean_j, Bound::non_negative());
  p.cruise_speed_mps = v.number_or("cruise_speed_mps", 0.0, Bound::closed(0.0, 100.0));
  read_energy(v, p);
  read_worlds(v, p);
  read_replan(v, p);
  return p;
}

Plan parse_plan(const nlohmann::json& plan) {
  const JsonReader root(plan, "");
  ObjectReader o = root.object();
  Plan p;
  p.mission = o.string("mission");
  p.status = o.required("status").named<SolveStatus>();
  p.method = o.string("method");
  p.reward = o.number("reward", Bound::non_negative());
  p.reward_available = o.number_or("reward_available", 0.0, Bound::non_negative());
  const JsonReader vehicles = o.required("vehicles");
  for (std::size_t i = 0; i < vehicles.array_size(); ++i) {
    const JsonReader v = vehicles.element(i);
    p.vehicles.push_back(parse_vehicle_plan(v.json(), v.path()));
  }
  p.unassigned = strings(o, "unassigned");
  if (auto m = o.optional("matrix")) {
    ObjectReader matrix = m->object();
    p.samples = static_cast<int>(matrix.required("samples").integer(0, 1'000'000'000));
    p.scenarios = static_cast<int>(matrix.required("scenarios").integer(0, 1'000'000'000));
    p.normality_rejected_fraction = matrix.number_or("normality_rejected_fraction", 0.0);
  }
  if (auto t = o.optional("timings")) {
    ObjectReader timings = t->object();
    p.timings = {timings.number_or("matrix_s", 0.0), timings.number_or("solve_s", 0.0),
                 timings.number_or("routes_s", 0.0)};
  }
  return p;
}

}  // namespace waverley::protocol
