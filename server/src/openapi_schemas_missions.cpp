// OpenAPI component schemas shared by every domain (errors, health, positions, this document)
// and those of missions and vessels as clients send them and the server stores and answers them.
#include "openapi_builders.hpp"

namespace waverley::server::openapi {

void add_common_schemas(J& s) {
  s["ErrorDetail"] =
      object({{"code",
               {{"type", "string"},
                {"enum",
                 {"invalid_field", "missing_field", "parse_error", "unsupported", "not_found",
                  "conflict", "too_large", "infeasible", "unauthorized", "forbidden",
                  "method_not_allowed", "queue_full", "draining", "internal"}}}},
              {"message", string("Human-readable.")},
              {"field", string("JSON pointer (or ?param) of the offending input; may be empty.")}},
             {"code", "message"}, true);
  s["Error"] = with_description(object({{"error", ref("ErrorDetail")}}, {"error"}, true),
                                "The one error shape; codes and statuses from protocol/error.hpp.");
  s["Health"] = object({{"status", {{"const", "ok"}}}}, {"status"}, true);
  s["LatLon"] = object({{"lat", number("WGS-84 degrees.")}, {"lon", number("WGS-84 degrees.")}},
                       {"lat", "lon"});
  // A position given either way (mission starts, task positions).
  s["PositionInput"] = {
      {"description", "WGS-84 {lat, lon} or local {east_m, north_m} metres about home."},
      {"type", "object"},
      {"properties",
       {{"lat", number()}, {"lon", number()}, {"east_m", number()}, {"north_m", number()}}},
      {"additionalProperties", false}};
  s["OpenApiDocument"] = with_description(
      object(
          {{"openapi", string("3.1.0")},
           {"info", map_of(J::object(), "title, version, description.")},
           {"paths", map_of(map_of(J::object(), "Operation by method."), "Path item per route.")},
           {"components", map_of(map_of(J::object(), "Part by name."), "Reusable parts by kind.")}},
          {"openapi", "info", "paths", "components"}),
      "This document (OpenAPI 3.1).");
}

namespace {

J mission_vehicle() {
  return object({{"id", string()},
                 {"vessel",
                  {{"description", "Preset or stored profile name, or an inline vessel."},
                   {"oneOf", J::array({string(), ref("Vessel")})}}},
                 {"vessel_ref", string("The preset or profile an inline vessel came from.")},
                 {"budget_j", number("Usable energy, J.")},
                 {"reserve_fraction", number("Battery reserve 0-1.")},
                 {"start", ref("PositionInput")},
                 {"cruise_speed_mps", number()}},
                {"id"}, true);
}

J mission_task() {
  return object({{"id", string("Unique, not \"home\".")},
                 {"position", ref("PositionInput")},
                 {"reward", {{"type", "number"}, {"minimum", 0}}},
                 {"kind", {{"enum", {"waypoint", "hold"}}}},
                 {"hold_s", number("Hold tasks only, s.")}},
                {"id", "position"}, true);
}

J environment() {
  return object(
      {{"wind", object({{"speed_mps", number()}, {"from_deg", number()}, {"gust_mps", number()}},
                       {}, true)},
       {"current", object({{"speed_mps", number()}, {"to_deg", number()}}, {}, true)},
       {"wind_speed_sigma", number()},
       {"wind_direction_sigma_deg", number()},
       {"current_speed_sigma", number()},
       {"current_direction_sigma_deg", number()}},
      {}, true);
}

J planner_options() {
  return object({{"mode", {{"enum", {"flight", "paper", "realistic"}}}},
                 {"samples", integer()},
                 {"scenarios", integer()},
                 {"route_scenarios", integer()},
                 {"fill_attempts", integer()},
                 {"seed", integer()},
                 {"threads", integer()},
                 {"time_limit_s", number()},
                 {"risk", object({{"mode", {{"enum", {"expected", "gaussian", "scenarios"}}}},
                                  {"alpha", number()}})},
                 {"delta_b", number()},
                 {"delta_p", number()},
                 {"delta_t", number()},
                 {"expected_turn_rad", number()}});
}

// A GeoJSON mission's feature: a Point with home or task properties.
J mission_feature() {
  return object(
      {{"type", {{"const", "Feature"}}},
       {"id", {{"type", {"string", "integer"}}}},
       {"geometry", object({{"type", {{"const", "Point"}}}, {"coordinates", array_of(number())}},
                           {"type", "coordinates"})},
       {"properties", map_of(J::object(),
                             "home: true, or a task's id, reward, kind, hold_s "
                             "(annotation keys name, title, description, comment, "
                             "marker-*, x-* ignored).")}},
      {"type", "geometry"});
}

}  // namespace

void add_mission_schemas(J& s) {
  s["Mission"] = with_description(
      object({{"version", integer("Protocol version (1).")},
              {"name", string()},
              {"type", {{"const", "FeatureCollection"}, {"description", "GeoJSON form only."}}},
              {"features", array_of(mission_feature())},
              {"bbox", array_of(number())},
              {"crs", map_of(J::object(), "GeoJSON 2008; WGS-84 only.")},
              {"home", ref("LatLon")},
              {"vehicles", array_of(mission_vehicle())},
              {"tasks", array_of(mission_task())},
              {"ordered", boolean("Visit the tasks in the listed order.")},
              {"environment", environment()},
              {"planner", planner_options()}}),
      "A mission, native JSON or a GeoJSON FeatureCollection (Content-Type application/json or "
      "application/geo+json), in the format documented in "
      "protocol/include/waverley/protocol/mission_io.hpp and examples/missions/.");
  s["MissionCreated"] =
      object({{"id", string()}, {"status", {{"const", "queued"}}}}, {"id", "status"}, true);
  s["MissionStatus"] =
      object({{"id", string()},
              {"status", {{"enum", {"queued", "planning", "ready", "failed"}}}},
              {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
              {"error",
               {{"oneOf", J::array({{{"type", "null"}}, ref("ErrorDetail")})},
                {"description", "The {code, message, field} of a failed mission, else null."}}},
              {"plan_version", nullable(integer("Current plan version."))},
              {"created", integer("Unix seconds.")}},
             {"id", "status", "progress"}, true);
}

}  // namespace waverley::server::openapi
