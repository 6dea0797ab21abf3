// Mission -> JSON, native and GeoJSON. Positions are written as WGS-84 only (the local metres
// follow from them and the home), vessels inline, so a written mission is self-contained.
#include "mission_parts.hpp"

namespace waverley::protocol {
namespace detail {

using nlohmann::json;

json latlon_to_json(LatLon p) { return {{"lat", p.lat_deg}, {"lon", p.lon_deg}}; }

json vehicles_to_json(const std::vector<Vehicle>& vehicles) {
  json out = json::array();
  for (const auto& v : vehicles) {
    json j = {{"id", v.id}, {"vessel", to_json(v.vessel)}};
    if (!v.vessel_ref.empty()) j["vessel_ref"] = v.vessel_ref;
    // Keep the reserve when that is what was asked for, so the budget follows the battery.
    if (v.reserve_fraction) {
      j["reserve_fraction"] = *v.reserve_fraction;
    } else {
      j["budget_j"] = v.budget_j;
    }
    if (v.state_of_charge < 1.0) j["state_of_charge"] = v.state_of_charge;
    j["start"] = latlon_to_json(v.start.geo);
    if (v.cruise_speed_mps) j["cruise_speed_mps"] = *v.cruise_speed_mps;
    out.push_back(std::move(j));
  }
  return out;
}

json environment_to_json(const Environment& e) {
  return {
      {"wind",
       {{"speed_mps", e.wind_speed_mps}, {"from_deg", e.wind_from_deg}, {"gust_mps", e.gust_mps}}},
      {"current", {{"speed_mps", e.current_speed_mps}, {"to_deg", e.current_to_deg}}},
      {"wind_speed_sigma", e.wind_speed_sigma},
      {"wind_direction_sigma_deg", e.wind_direction_sigma_deg},
      {"current_speed_sigma", e.current_speed_sigma},
      {"current_direction_sigma_deg", e.current_direction_sigma_deg}};
}

json planner_to_json(const PlannerOptions& p) {
  return {{"mode", to_string(p.mode)},
          {"samples", p.samples},
          {"scenarios", p.scenarios},
          {"route_scenarios", p.route_scenarios},
          {"fill_attempts", p.fill_attempts},
          {"seed", p.seed},
          {"threads", p.threads},
          {"time_limit_s", p.time_limit_s},
          {"risk",
           {{"mode", to_string(p.risk.mode)},
            {"alpha", p.risk.alpha},
            {"run_out_alpha", p.risk.run_out_alpha}}},
          {"checks", to_string(p.checks)},
          {"delta_b", p.delta_b},
          {"delta_p", p.delta_p},
          {"delta_t", p.delta_t},
          {"delta_r", p.delta_r},
          {"expected_turn_rad", p.expected_turn_rad}};
}

namespace {

json task_properties(const Task& t) {
  json j = {{"id", t.id}, {"reward", t.reward}, {"kind", to_string(t.kind)}};
  if (t.kind == TaskKind::kHold) j["hold_s"] = t.hold_s;
  return j;
}

json point_feature(LatLon p, json properties) {
  return {{"type", "Feature"},
          {"geometry", {{"type", "Point"}, {"coordinates", {p.lon_deg, p.lat_deg}}}},
          {"properties", std::move(properties)}};
}

}  // namespace
}  // namespace detail

nlohmann::json to_json(const Mission& m) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const auto& t : m.tasks) {
    nlohmann::json j = detail::task_properties(t);
    j["position"] = detail::latlon_to_json(t.position.geo);
    tasks.push_back(std::move(j));
  }
  return {{"version", m.version},
          {"name", m.name},
          {"home", detail::latlon_to_json(m.home_geo)},
          {"ordered", m.ordered},
          {"vehicles", detail::vehicles_to_json(m.vehicles)},
          {"tasks", std::move(tasks)},
          {"environment", detail::environment_to_json(m.environment)},
          {"planner", detail::planner_to_json(m.planner)}};
}

nlohmann::json to_geojson(const Mission& m) {
  nlohmann::json features = nlohmann::json::array();
  features.push_back(detail::point_feature(m.home_geo, {{"home", true}}));
  for (const auto& t : m.tasks) {
    features.push_back(detail::point_feature(t.position.geo, detail::task_properties(t)));
  }
  return {{"type", "FeatureCollection"},
          {"version", m.version},
          {"name", m.name},
          {"ordered", m.ordered},
          {"features", std::move(features)},
          {"vehicles", detail::vehicles_to_json(m.vehicles)},
          {"environment", detail::environment_to_json(m.environment)},
          {"planner", detail::planner_to_json(m.planner)}};
}

}  // namespace waverley::protocol
