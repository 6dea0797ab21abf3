#include "waverley/server/plan_export.hpp"

#include "waverley/protocol/error.hpp"

#include <map>

namespace waverley::server {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Task entries are ids (first slice) or objects with an "id" (plans with positions).
std::string task_id(const json& entry) {
  if (entry.is_string()) return entry.get<std::string>();
  if (entry.is_object() && entry.contains("id") && entry["id"].is_string()) {
    return entry["id"].get<std::string>();
  }
  throw Error(ErrorCode::kInternal, "plan task entry without an id: " + entry.dump());
}

const protocol::Task& find_task(const protocol::Mission& m, const std::string& id) {
  for (const auto& t : m.tasks) {
    if (t.id == id) return t;
  }
  throw Error(ErrorCode::kInternal, "the plan names task \"" + id + "\" the mission does not have");
}

const protocol::Vehicle* find_vehicle(const protocol::Mission& m, const std::string& id) {
  for (const auto& v : m.vehicles) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

ordered_json lon_lat(const protocol::LatLon& p) {
  return ordered_json::array({p.lon_deg, p.lat_deg});
}

ordered_json point_feature(const protocol::LatLon& p, ordered_json properties) {
  return {{"type", "Feature"},
          {"geometry", {{"type", "Point"}, {"coordinates", lon_lat(p)}}},
          {"properties", std::move(properties)}};
}

ordered_json number_or_null(const json& plan_vehicle, const char* key) {
  if (plan_vehicle.contains(key) && plan_vehicle[key].is_number()) return plan_vehicle[key];
  return nullptr;
}

std::string vehicle_id(const json& plan_vehicle) {
  if (!plan_vehicle.is_object() || !plan_vehicle.contains("id") ||
      !plan_vehicle["id"].is_string()) {
    throw Error(ErrorCode::kInternal, "plan vehicle without an id");
  }
  return plan_vehicle["id"].get<std::string>();
}

const json& plan_vehicles(const json& plan) {
  static const json empty = json::array();
  if (!plan.is_object() || !plan.contains("vehicles")) return empty;
  return plan["vehicles"];
}

const json& plan_tasks(const json& plan_vehicle) {
  static const json empty = json::array();
  if (!plan_vehicle.contains("tasks") || !plan_vehicle["tasks"].is_array()) return empty;
  return plan_vehicle["tasks"];
}

// The vehicle's start in the mission (the mission home unless it says otherwise).
protocol::LatLon start_of(const protocol::Mission& m, const std::string& vehicle) {
  const protocol::Vehicle* v = find_vehicle(m, vehicle);
  return v ? v->start.geo : m.home_geo;
}

// Where the route begins: the plan's "start" when it has one (after a replan, the location the
// vehicle replanned from), else the vehicle's start in the mission.
protocol::LatLon route_start(const protocol::Mission& m, const json& plan_vehicle,
                             const std::string& vehicle) {
  if (plan_vehicle.contains("start")) {
    const json& s = plan_vehicle["start"];
    if (s.is_object() && s.contains("lat") && s.contains("lon") && s["lat"].is_number() &&
        s["lon"].is_number()) {
      return {s["lat"].get<double>(), s["lon"].get<double>()};
    }
  }
  return start_of(m, vehicle);
}

ordered_json waypoint(int jump_id, const protocol::LatLon& p, double hold_s, double radius_m) {
  return {{"type", "SimpleItem"},
          {"autoContinue", true},
          {"command", kMavCmdNavWaypoint},
          {"doJumpId", jump_id},
          {"frame", kMavFrameGlobalRelativeAlt},
          // hold (s), acceptance radius (m), pass radius, yaw (null: keep), lat, lon, alt
          {"params", ordered_json::array({hold_s, radius_m, 0, nullptr, p.lat_deg, p.lon_deg, 0})},
          {"Altitude", 0},
          {"AltitudeMode", 1},
          {"AMSLAltAboveTerrain", nullptr}};
}

}  // namespace

ordered_json plan_geojson(const protocol::Mission& mission, const json& plan) {
  // task id -> (vehicle, 1-based order)
  std::map<std::string, std::pair<std::string, int>> assigned;
  // task id -> (vehicle, "completed" | "skipped"), from replanned vehicle parts
  std::map<std::string, std::pair<std::string, std::string>> done;
  ordered_json routes = ordered_json::array();
  for (const json& v : plan_vehicles(plan)) {
    const std::string vid = vehicle_id(v);
    for (const char* key : {"completed", "skipped"}) {
      if (!v.contains(key) || !v[key].is_array()) continue;
      for (const json& entry : v[key]) done[task_id(entry)] = {vid, key};
    }
    ordered_json coordinates = ordered_json::array({lon_lat(route_start(mission, v, vid))});
    ordered_json ids = ordered_json::array();
    int order = 0;
    for (const json& entry : plan_tasks(v)) {
      const protocol::Task& task = find_task(mission, task_id(entry));
      assigned[task.id] = {vid, ++order};
      coordinates.push_back(lon_lat(task.position.geo));
      ids.push_back(task.id);
    }
    coordinates.push_back(lon_lat(mission.home_geo));
    routes.push_back({{"type", "Feature"},
                      {"geometry", {{"type", "LineString"}, {"coordinates", coordinates}}},
                      {"properties",
                       {{"kind", "route"},
                        {"vehicle", vid},
                        {"tasks", ids},
                        {"reward", number_or_null(v, "reward")},
                        {"energy_mean_j", number_or_null(v, "energy_mean_j")},
                        {"energy_std_j", number_or_null(v, "energy_std_j")},
                        {"budget_j", number_or_null(v, "budget_j")},
                        {"p_exceed_gaussian", number_or_null(v, "p_exceed_gaussian")},
                        {"p_exceed_scenarios", number_or_null(v, "p_exceed_scenarios")}}}});
  }

  ordered_json features = ordered_json::array();
  features.push_back(
      point_feature(mission.home_geo, {{"home", true}, {"kind", "home"}, {"name", mission.name}}));
  for (const protocol::Task& task : mission.tasks) {
    ordered_json properties = {
        {"id", task.id},      {"reward", task.reward}, {"kind", protocol::to_string(task.kind)},
        {"vehicle", nullptr}, {"order", nullptr},      {"status", "unassigned"}};
    if (task.kind == protocol::TaskKind::kHold) properties["hold_s"] = task.hold_s;
    if (auto it = assigned.find(task.id); it != assigned.end()) {
      properties["vehicle"] = it->second.first;
      properties["order"] = it->second.second;
      properties["status"] = "planned";
    } else if (auto d = done.find(task.id); d != done.end()) {
      properties["vehicle"] = d->second.first;
      properties["status"] = d->second.second;
    }
    features.push_back(point_feature(task.position.geo, std::move(properties)));
  }
  for (auto& route : routes) features.push_back(std::move(route));
  return {{"type", "FeatureCollection"}, {"name", mission.name}, {"features", features}};
}

ordered_json qgc_plan(const protocol::Mission& mission, const json& plan,
                      const std::string& vehicle) {
  const json* pv = nullptr;
  for (const json& v : plan_vehicles(plan)) {
    if (vehicle_id(v) == vehicle) pv = &v;
  }
  if (!pv) throw Error(ErrorCode::kNotFound, "the plan has no vehicle " + vehicle, "vehicle");
  const protocol::Vehicle* mv = find_vehicle(mission, vehicle);
  const double speed = mv ? mv->speed_mps() : 0.0;
  const double radius = mv && mv->vessel.control.arrival_radius_m > 0.0
                            ? mv->vessel.control.arrival_radius_m
                            : kDefaultAcceptanceRadiusM;
  const protocol::LatLon start = start_of(mission, vehicle);

  ordered_json items = ordered_json::array();
  int jump_id = 0;
  for (const json& entry : plan_tasks(*pv)) {
    const protocol::Task& task = find_task(mission, task_id(entry));
    const double hold = task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0;
    items.push_back(waypoint(++jump_id, task.position.geo, hold, radius));
  }
  // An explicit waypoint at the mission home (the rendezvous) rather than RTL, which would go
  // to wherever the vehicle was armed.
  items.push_back(waypoint(++jump_id, mission.home_geo, 0.0, radius));

  ordered_json qgc_mission = {
      {"version", 2},
      {"firmwareType", kMavAutopilotArdupilot},
      {"vehicleType", kMavTypeSurfaceBoat},
      {"globalPlanAltitudeMode", 1},
      {"cruiseSpeed", speed},
      {"hoverSpeed", speed},
      {"plannedHomePosition", ordered_json::array({start.lat_deg, start.lon_deg, 0})},
      {"items", items}};
  return {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "QGroundControl"},
      {"mission", qgc_mission},
      {"geoFence",
       {{"circles", ordered_json::array()}, {"polygons", ordered_json::array()}, {"version", 2}}},
      {"rallyPoints", {{"points", ordered_json::array()}, {"version", 2}}}};
}

}  // namespace waverley::server
