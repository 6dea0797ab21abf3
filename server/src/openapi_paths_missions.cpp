// OpenAPI paths of the operations endpoints (health, metrics, this document), the missions and
// their plans and events, and the plan exports.
#include "openapi_builders.hpp"

namespace waverley::server::openapi {

void add_ops_paths(J& paths) {
  add(paths, "/healthz", "get",
      without_token(operation(
          "getHealth", "operations", "Health check",
          "Cheap liveness check for load balancers: no store access, no computation. "
          "No token. 503 `draining` while the server shuts down.",
          with_errors({{"200", json_response("Serving.", ref("Health"))}}, {"Draining"}))));
  add(paths, "/metrics", "get",
      operation(
          "getMetrics", "operations", "Prometheus metrics",
          "Prometheus text exposition format 0.0.4: `waverley_http_requests_total{method, route, "
          "status}`, `waverley_http_request_duration_seconds{route}` (histogram), "
          "`waverley_jobs_queued`, `waverley_jobs_running`, `waverley_replan_duration_seconds` "
          "(histogram), `waverley_process_uptime_seconds`, `process_start_time_seconds`. Routes "
          "are the patterns of this document, never raw ids. Operator token (Prometheus: "
          "`authorization: {type: Bearer, credentials_file: ...}`).",
          with_errors({{"200", json_response("Metrics.", {{"type", "string"}},
                                             "text/plain; version=0.0.4")}},
                      {"Unauthorized", "Forbidden"})));
  add(paths, "/openapi.json", "get",
      without_token(operation(
          "getOpenApi", "operations", "This document",
          "The OpenAPI 3.1 description of every endpoint. No token: it describes the API "
          "and reveals no data.",
          with_errors({{"200", json_response("OpenAPI 3.1 document.", ref("OpenApiDocument"))}},
                      {}))));
}

void add_mission_paths(J& paths) {
  add(paths, "/v1/missions", "post",
      operation(
          "createMission", "missions", "Create a mission and queue its planning",
          "Validates the mission (native JSON or GeoJSON) and the server limits before anything "
          "is stored, then queues a planning job. Vessels must be built-in presets, stored "
          "vessel profiles (POST /v1/vessels; copied into the stored mission) or inline objects.",
          with_errors(
              {{"201", json_response("Stored and queued; Location: /v1/missions/{id}.",
                                     ref("MissionCreated"))}},
              {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge", "QueueFull"}),
          J::array(), json_body(ref("Mission"), "The mission (native JSON or GeoJSON).", true)));
  add(paths, "/v1/missions/{id}", "get",
      operation(
          "getMission", "missions", "Mission status",
          "Status, progress 0-1, the error of a failed mission and the current plan "
          "version. `?wait=S` (at most 60) blocks until ready or failed.",
          with_errors({{"200", json_response("The status.", ref("MissionStatus"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
          J::array({mission_id(), query_param("wait", "Seconds to wait for ready/failed (<= 60).",
                                              {{"type", "number"}, {"minimum", 0}})})));
  add(paths, "/v1/missions/{id}/plan", "get",
      operation("getPlan", "missions", "The latest plan",
                "The latest plan version of the mission; 404 until it is planned.",
                with_errors({{"200", json_response("The plan.", ref("Plan"))}},
                            {"Unauthorized", "Forbidden", "NotFound"}),
                J::array({mission_id()})));
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/plan", "get",
      operation(
          "getVehiclePlan", "missions", "One vehicle's plan",
          "The vehicle's part of the latest plan. Operators, and the vehicle token of "
          "`vehicle` (403 for any other vehicle).",
          with_errors({{"200", json_response("The vehicle's plan.", ref("VehiclePlanResponse"))}},
                      {"Unauthorized", "Forbidden", "NotFound"}),
          vehicle_params()));

  add(paths, "/v1/missions/{id}/events", "get",
      operation("getMissionEvents", "missions", "Mission events (server-sent events)",
                "text/event-stream: status changes, plan versions, replans, telemetry and "
                "vehicle events of the mission, as `id: N` / `event: NAME` / `data: JSON` "
                "records, with heartbeats. Resumes after Last-Event-ID (or ?since=N); ?once=1 "
                "answers the events so far and closes. Open streams are capped (503 "
                "queue_full). Operator token.",
                with_errors({{"200", json_response("An event stream.", {{"type", "string"}},
                                                   "text/event-stream")}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "QueueFull"}),
                J::array({mission_id(),
                          query_param("since", "Resume after this event id.",
                                      {{"type", "integer"}, {"minimum", 0}}),
                          flag_query("once", "1: the events so far, then close."),
                          {{"name", "Last-Event-ID"},
                           {"in", "header"},
                           {"required", false},
                           {"description", "Set by a reconnecting EventSource; wins over ?since."},
                           {"schema", {{"type", "string"}}}}})));
}

void add_export_paths(J& paths) {
  add(paths, "/v1/missions/{id}/plan.geojson", "get",
      operation("getPlanGeoJson", "exports", "The plan as GeoJSON",
                "RFC 7946 FeatureCollection ([lon, lat]): the home point, every task point "
                "(properties id, reward, kind, hold_s, vehicle, 1-based order, status "
                "planned|completed|skipped|unassigned) and one LineString per vehicle route, start "
                "-> tasks -> home "
                "(properties vehicle, tasks, reward, energy_mean_j, energy_std_j, budget_j, "
                "p_exceed_gaussian, p_exceed_scenarios). Foreign members mission and "
                "plan_version.",
                with_errors({{"200", json_response("GeoJSON.", ref("GeoJsonFeatureCollection"),
                                                   "application/geo+json")}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({mission_id(), version_query()})));
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/mission.plan", "get",
      operation("getVehicleQgcPlan", "exports", "The vehicle's route as a QGroundControl .plan",
                "QGroundControl plan file (fileType Plan, version 1; mission version 2, "
                "firmwareType 3 ArduPilot, vehicleType 11 surface boat): one "
                "MAV_CMD_NAV_WAYPOINT (16) per task in order, frame 3, params [hold s, "
                "acceptance radius m, 0, null, lat, lon, 0], then a waypoint at the mission home. "
                "Operators and the vehicle token of `vehicle`.",
                with_errors({{"200", json_response("QGC plan.", ref("QgcPlan"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({mission_id(), vehicle_id(), version_query()})));
}

}  // namespace waverley::server::openapi
