#include "waverley/protocol/plan.hpp"

#include "waverley/protocol/mission_io.hpp"

#include <cmath>

namespace waverley::protocol {
namespace {

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

// Rounded to `step`: the worlds' thousands of numbers at the precision they carry, so that the
// document stays small (0.1 J against legs of kilojoules).
nlohmann::json rounded(const std::vector<double>& values, double step) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(std::round(v / step) * step);
  return out;
}

nlohmann::json worlds_json(const RouteWorlds& w) {
  nlohmann::json legs = nlohmann::json::array();
  for (std::size_t k = 0; k < w.leg_j.size(); ++k) {
    legs.push_back({{"energy_j", rounded(w.leg_j[k], 0.1)},
                    {"duration_s", rounded(w.leg_s[k], 0.01)},
                    {"home_j", rounded(w.home_j[k], 0.1)}});
  }
  return {{"index", w.index},
          {"wind_east_mps", rounded(w.wind_east_mps, 0.001)},
          {"wind_north_mps", rounded(w.wind_north_mps, 0.001)},
          {"legs", std::move(legs)}};
}

}  // namespace

nlohmann::json to_json(const Position& p) {
  return {{"lat", p.geo.lat_deg},
          {"lon", p.geo.lon_deg},
          {"x_m", p.local.east_m},
          {"y_m", p.local.north_m}};
}

nlohmann::json to_json(const VehiclePlan& v) {
  nlohmann::json legs = nlohmann::json::array();
  for (const PlannedLeg& leg : v.legs) {
    nlohmann::json l = {
        {"from", leg.from}, {"to", leg.to}, {"mean_j", leg.mean_j}, {"std_j", leg.std_j}};
    if (std::isfinite(leg.p50_j)) {
      l["p05_j"] = leg.p05_j;
      l["p50_j"] = leg.p50_j;
      l["p95_j"] = leg.p95_j;
    }
    legs.push_back(std::move(l));
  }
  nlohmann::json stops = nlohmann::json::array();
  for (const PlannedTask& t : v.stops) {
    nlohmann::json stop = to_json(t.position);
    stop["id"] = t.id;
    stop["reward"] = t.reward;
    stop["kind"] = std::string(to_string(t.kind));
    stop["hold_s"] = t.hold_s;
    stops.push_back(std::move(stop));
  }
  const SupervisorSettings& s = v.supervisor;
  nlohmann::json energy = {
      {"evaluation", v.evaluation}, {"route_scenarios", v.route_scenarios}, {"repairs", v.repairs}};
  if (v.evaluation == "route_flights") {
    energy["p05_j"] = number_or_null(v.energy_p05_j);
    energy["p50_j"] = number_or_null(v.energy_p50_j);
    energy["p95_j"] = number_or_null(v.energy_p95_j);
    energy["duration_mean_s"] = number_or_null(v.duration_mean_s);
  }
  nlohmann::json j = {{"id", v.vehicle},
                      {"budget_j", v.budget_j},
                      {"tasks", v.tasks},
                      {"ordered_tasks", stops},
                      {"reward", v.reward},
                      {"energy_mean_j", v.energy_mean_j},
                      {"energy_std_j", v.energy_std_j},
                      {"p_exceed_gaussian", number_or_null(v.p_exceed_gaussian)},
                      {"p_exceed_scenarios", number_or_null(v.p_exceed_scenarios)},
                      {"p_run_out", number_or_null(v.p_run_out)},
                      {"legs", legs},
                      {"start", to_json(v.start)},
                      {"home", to_json(v.home)},
                      {"battery",
                       {{"capacity_j", s.battery_capacity_j},
                        {"capacity_std_j", s.battery_capacity_std_j},
                        {"limit_voltage_v", s.limit_voltage_v},
                        {"state_of_charge", s.state_of_charge},
                        {"usable_j", number_or_null(s.usable_j)},
                        {"usable_std_j", number_or_null(s.usable_std_j)}}},
                      {"thresholds",
                       {{"checks", std::string(to_string(s.checks))},
                        {"delta_b", s.delta_b},
                        {"delta_p", s.delta_p},
                        {"delta_t", s.delta_t},
                        {"delta_r", s.delta_r}}},
                      {"replan_basis_j", v.replan_basis_j},
                      {"cruise_speed_mps", v.cruise_speed_mps},
                      {"energy", energy}};
  if (!v.worlds.empty()) j["worlds"] = worlds_json(v.worlds);
  if (v.replanned) {
    j["completed"] = v.completed;
    j["skipped"] = v.skipped;
    j["task_energies_j"] = v.task_energies_j;
    j["route_version"] = v.route_version;
    j["return_home"] = v.return_home;
    j["replan_status"] = std::string(core::name_of(v.replan_status));
  }
  return j;
}

nlohmann::json to_json(const Plan& plan) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehiclePlan& v : plan.vehicles) vehicles.push_back(to_json(v));
  return {{"mission", plan.mission},
          {"status", std::string(core::name_of(plan.status))},
          {"method", plan.method},
          {"reward", plan.reward},
          {"reward_available", plan.reward_available},
          {"vehicles", vehicles},
          {"unassigned", plan.unassigned},
          {"matrix",
           {{"samples", plan.samples},
            {"scenarios", plan.scenarios},
            {"normality_rejected_fraction", plan.normality_rejected_fraction}}},
          {"timings",
           {{"matrix_s", plan.timings.matrix_s},
            {"solve_s", plan.timings.solve_s},
            {"routes_s", plan.timings.routes_s}}}};
}

nlohmann::json vehicle_plan_document(const std::string& mission, int plan_version, const Plan& plan,
                                     const VehiclePlan& vehicle) {
  return {{"mission", mission},
          {"plan_version", plan_version},
          {"status", std::string(core::name_of(plan.status))},
          {"method", plan.method},
          {"vehicle", to_json(vehicle)}};
}

}  // namespace waverley::protocol
