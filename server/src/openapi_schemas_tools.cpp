// OpenAPI component schemas of the stateless tools (the energy matrix of POST /v1/energy, the
// matrix instance and answer of POST /v1/solve) and of the plan exports (GeoJSON, QGC .plan).
#include "openapi_builders.hpp"

namespace waverley::server::openapi {
namespace {

// Matrix entries that are NaN (the diagonal's statistics, zero spread) are written as null.
const J kFigure = {{"type", {"number", "null"}}};

J normality() {
  return object({{"test", {{"const", "anderson-darling"}}},
                 {"critical_5pct", number("A*² critical value at 5 %.")},
                 {"legs_tested", integer()},
                 {"legs_rejected", integer()},
                 {"fraction_rejected", kFigure},
                 {"mean_statistic", kFigure},
                 {"statistic", matrix_of(kFigure)}},
                {}, true);
}

void add_energy(J& s) {
  s["EnergyMatrix"] = with_description(
      object(
          {{"nodes", with_description(array_of(string()),
                                      "Node ids in matrix order: \"home\", then the tasks.")},
           {"samples", integer()},
           {"scenarios", integer()},
           {"mean_j", matrix_of(kFigure)},
           {"std_j", matrix_of(kFigure)},
           {"skewness", matrix_of(kFigure)},
           {"normality", normality()},
           {"timings", object({{"setup_s", number()},
                               {"sampling_s", number()},
                               {"total_s", number()},
                               {"sample_legs_per_s", number()},
                               {"threads", integer()}},
                              {}, true)},
           {"scenario_bytes", integer("Memory the scenario samples take, bytes.")},
           {"scenarios_j",
            with_description(array_of(matrix_of(number())), "With ?scenarios=1: [i][j][s], J.")},
           {"vehicle", string()},
           {"vessel", string()},
           {"mode", {{"enum", {"flight", "paper", "realistic"}}}},
           {"seed", integer()},
           {"cruise_speed_mps", number()},
           {"optimal_cruise_speed",
            object({{"speed_mps", number()}, {"energy_per_m_j", number()}, {"at_bound", boolean()}},
                   {}, true)}},
          {"nodes", "mean_j", "std_j"}, true),
      "The document `waverley energy` prints (energy::energy_document).");
}

void add_solver(J& s) {
  s["MatrixInstance"] = object({{"start", integer("Start node.")},
                                {"end", integer("End node.")},
                                {"rewards", array_of({{"type", "number"}, {"minimum", 0}})},
                                {"budgets", array_of({{"type", "number"}, {"minimum", 0}})},
                                {"cost",
                                 {{"description", "Square matrix, row = from; diagonal ignored."},
                                  {"type", "array"},
                                  {"items", array_of({{"type", "number"}, {"minimum", 0}})}}}},
                               {"start", "end", "rewards", "budgets", "cost"}, true);
  s["SolveResult"] =
      object({{"reward", number()},
              {"routes", matrix_of(integer())},
              {"seconds", number()},
              {"status", {{"enum", {"optimal", "feasible", "time_limit", "infeasible"}}}}},
             {"reward", "routes", "status"}, true);
}

J geojson_feature() {
  return object(
      {{"type", {{"const", "Feature"}}},
       {"geometry",
        object({{"type", {{"enum", {"Point", "LineString"}}}},
                {"coordinates",
                 {{"description", "[lon, lat] (Point) or [[lon, lat], ...] (LineString)."},
                  {"type", "array"}}}},
               {"type", "coordinates"}, true)},
       {"properties",
        map_of(J::object(),
               "home: {home: true, kind: home, name}; task: {id, reward, kind, hold_s, vehicle, "
               "order, status}; route: {kind: route, vehicle, tasks, reward, energy_mean_j, "
               "energy_std_j, budget_j, p_exceed_gaussian, p_exceed_scenarios}.")}},
      {"type", "geometry", "properties"}, true);
}

J qgc_mission() {
  return object({{"version", {{"const", 2}}},
                 {"firmwareType", integer("3: ArduPilot.")},
                 {"vehicleType", integer("11: surface boat.")},
                 {"globalPlanAltitudeMode", integer()},
                 {"cruiseSpeed", number()},
                 {"hoverSpeed", number()},
                 {"plannedHomePosition", array_of(number())},
                 {"items", array_of(map_of(J::object(),
                                           "SimpleItem: type, command 16, doJumpId, frame, "
                                           "params [7], autoContinue, AltitudeMode, ..."))}},
                {"version", "items"}, true);
}

void add_exports(J& s) {
  s["GeoJsonFeatureCollection"] =
      with_description(object({{"type", {{"const", "FeatureCollection"}}},
                               {"name", string("The mission's name.")},
                               {"features", array_of(geojson_feature())},
                               {"mission", string()},
                               {"plan_version", integer()}},
                              {"type", "features"}, true),
                       "RFC 7946; coordinates [lon, lat].");
  const J empty_list = [] {
    J l = object({{"version", integer()}}, {}, false);
    l["additionalProperties"] = array_of(J::object());
    return l;
  }();
  s["QgcPlan"] = with_description(object({{"fileType", {{"const", "Plan"}}},
                                          {"version", {{"const", 1}}},
                                          {"groundStation", string()},
                                          {"mission", qgc_mission()},
                                          {"geoFence", empty_list},
                                          {"rallyPoints", empty_list}},
                                         {"fileType", "version", "mission"}, true),
                                  "QGroundControl plan file.");
}

}  // namespace

void add_tool_schemas(J& s) {
  add_energy(s);
  add_solver(s);
  add_exports(s);
}

}  // namespace waverley::server::openapi
