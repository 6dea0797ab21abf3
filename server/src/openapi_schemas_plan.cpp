// OpenAPI component schemas of plans: the mission plan, one vehicle's part of it (as planned
// and after replans) and the replan request and answer (SPEC §3).
#include "openapi_builders.hpp"

namespace waverley::server::openapi {
namespace {

const J kSolverStatus = {{"enum", {"optimal", "feasible", "time_limit", "infeasible"}}};
const J kMethod = {{"enum", {"top", "ordered", "sequential"}}};
// Figures that are NaN in the planner (no scenarios, no spread) are written as null.
J figure(const std::string& description) { return nullable(number(description)); }

void add_route_parts(J& s) {
  s["PlanTask"] = {
      {"description", "A visited task: its id, or an object with the id and its position."},
      {"oneOf",
       {string(), object({{"id", string()},
                          {"lat", number("WGS-84 degrees.")},
                          {"lon", number("WGS-84 degrees.")},
                          {"reward", number()},
                          {"kind", {{"enum", {"waypoint", "hold"}}}}},
                         {"id"})}}};
  s["PlannedLeg"] = object({{"from", string("Node id, or \"location\" for a replan's first leg.")},
                            {"to", string()},
                            {"mean_j", figure("Expected leg energy, J.")},
                            {"std_j", figure("Leg energy standard deviation, J.")},
                            {"p05_j", figure("Flight mode: 5th percentile, J.")},
                            {"p50_j", figure("Flight mode: median, J.")},
                            {"p95_j", figure("Flight mode: 95th percentile, J.")}},
                           {"from", "to", "mean_j", "std_j"}, true);
  s["Position"] = object({{"lat", number("WGS-84 degrees.")},
                          {"lon", number("WGS-84 degrees.")},
                          {"x_m", number("Local metres east of home.")},
                          {"y_m", number("Local metres north of home.")}},
                         {"lat", "lon", "x_m", "y_m"}, true);
  s["OrderedTask"] = object({{"id", string()},
                             {"lat", number()},
                             {"lon", number()},
                             {"x_m", number()},
                             {"y_m", number()},
                             {"reward", number()},
                             {"kind", {{"enum", {"waypoint", "hold"}}}},
                             {"hold_s", number()}},
                            {"id"}, true);
  s["RouteEnergy"] = with_description(
      object({{"evaluation", {{"enum", {"matrix", "route_flights"}}}},
              {"route_scenarios", integer()},
              {"repairs", integer()},
              {"p05_j", figure("route_flights: 5th percentile of the route energy, J.")},
              {"p50_j", figure("route_flights: median, J.")},
              {"p95_j", figure("route_flights: 95th percentile, J.")},
              {"duration_mean_s", figure("route_flights: mean duration, s.")}},
             {"evaluation"}, true),
      "How the route's energy was evaluated: matrix sums, or the route flown in every scenario.");
}

J supervisor_parts() {
  return {
      {"battery", with_description(object({{"capacity_j", number()},
                                           {"capacity_std_j", number()},
                                           {"limit_voltage_v", number()}},
                                          {}, true),
                                   "H_b and its uncertainty, V_lim.")},
      {"thresholds",
       with_description(
           object({{"delta_b", number()}, {"delta_p", number()}, {"delta_t", number()}}, {}, true),
           "Supervisor thresholds δ_b, δ_p, δ_t (negative: check disabled).")}};
}

void add_vehicle_plan(J& s) {
  J properties = {
      {"id", string()},
      {"budget_j", number("Energy budget the route was planned against, J.")},
      {"tasks", array_of(ref("PlanTask"))},
      {"ordered_tasks", array_of(ref("OrderedTask"))},
      {"legs", array_of(ref("PlannedLeg"))},
      {"reward", number()},
      {"energy_mean_j", number("Route energy mean μ_Hp, J.")},
      {"energy_std_j", number("Route energy standard deviation σ_Hp, J.")},
      {"p_exceed_gaussian", figure("P(energy > budget), Gaussian sum.")},
      {"p_exceed_scenarios", figure("P(energy > budget), from the scenarios.")},
      {"start", ref("Position")},
      {"home", ref("Position")},
      {"replan_basis_j", number("μ_Hp of the initial route, the basis of energy_consumed_j.")},
      {"cruise_speed_mps", number()},
      {"energy", ref("RouteEnergy")},
      {"completed", array_of(string("Task id (after a replan)."))},
      {"skipped", array_of(string("Task id (after a replan)."))},
      {"task_energies_j",
       map_of(number(), "After a replan: measured energy per completed task id, J, cumulative.")},
      {"replan_status",
       with_description(kSolverStatus, "After a replan: the replan's solver status.")},
      {"return_home", boolean("After a replan: the route goes straight home (no energy for "
                              "more).")},
      {"route_version", integer("Plan version of this vehicle's latest route.")}};
  const J supervisor = supervisor_parts();
  for (const auto& [key, value] : supervisor.items()) properties[key] = value;
  s["VehiclePlan"] = {{"type", "object"},
                      {"required", {"id", "tasks"}},
                      {"properties", std::move(properties)},
                      {"additionalProperties", false}};
}

}  // namespace

void add_plan_schemas(J& s) {
  add_route_parts(s);
  add_vehicle_plan(s);
  s["Plan"] = object(
      {{"mission", string()},
       {"status", kSolverStatus},
       {"method", kMethod},
       {"reward", number()},
       {"reward_available", number()},
       {"vehicles", array_of(ref("VehiclePlan"))},
       {"unassigned", array_of(string())},
       {"matrix",
        object({{"samples", integer()},
                {"scenarios", integer()},
                {"normality_rejected_fraction", figure("Legs whose normality was rejected.")}},
               {}, true)},
       {"timings",
        object({{"matrix_s", number()}, {"solve_s", number()}, {"routes_s", number()}}, {}, true)},
       {"plan_version", integer("Plan version, from 1.")}},
      {"vehicles", "plan_version"}, true);
  s["VehiclePlanResponse"] = object({{"mission", string()},
                                     {"plan_version", integer()},
                                     {"status", kSolverStatus},
                                     {"method", kMethod},
                                     {"vehicle", ref("VehiclePlan")}},
                                    {"mission", "plan_version", "vehicle"}, true);
}

}  // namespace waverley::server::openapi
