// The API description, written by hand from issue 4 and the handlers: paths exactly as
// registered (ServerContext::route), parameters, bodies, responses and the security of each
// operation. Adding a route without an entry here fails tests/server/openapi_test.cpp.
#include "waverley/server/openapi.hpp"

#include <string>
#include <utility>
#include <vector>

namespace waverley::server {
namespace {

using J = nlohmann::ordered_json;

J ref(const std::string& schema) { return {{"$ref", "#/components/schemas/" + schema}}; }
J response_ref(const std::string& name) { return {{"$ref", "#/components/responses/" + name}}; }
J array_of(J items) { return {{"type", "array"}, {"items", std::move(items)}}; }
J number(const std::string& description) {
  return {{"type", "number"}, {"description", description}};
}
J integer(const std::string& description) {
  return {{"type", "integer"}, {"description", description}};
}
J string(const std::string& description) {
  return {{"type", "string"}, {"description", description}};
}
J nullable(J schema) {
  J s = std::move(schema);
  s["type"] = J::array({s["type"], "null"});
  return s;
}
J matrix_of(J item) { return array_of(array_of(std::move(item))); }

J json_body(J schema, const std::string& description) {
  return {{"required", true},
          {"description", description},
          {"content", {{"application/json", {{"schema", std::move(schema)}}}}}};
}
J json_response(const std::string& description, J schema,
                const std::string& type = "application/json") {
  return {{"description", description}, {"content", {{type, {{"schema", std::move(schema)}}}}}};
}

J path_param(const std::string& name, const std::string& description) {
  return {{"name", name},
          {"in", "path"},
          {"required", true},
          {"description", description},
          {"schema", {{"type", "string"}}}};
}
J query_param(const std::string& name, const std::string& description, J schema) {
  return {{"name", name},
          {"in", "query"},
          {"required", false},
          {"description", description},
          {"schema", std::move(schema)}};
}
const J kMissionId = path_param("id", "Mission id (as returned by POST /v1/missions).");
const J kVehicleId = path_param("vehicle", "Vehicle id within the mission.");
const J kVersionQuery = query_param("version", "Plan version to export (default: the latest).",
                                    {{"type", "integer"}, {"minimum", 1}});

const J kOperator = J::array({{{"bearerAuth", J::array()}}});
const J kNoAuth = J::array();

struct Operation {
  std::string path, method;
  J spec;
};

// The standard error responses an operation may give, by HTTP status.
J with_errors(J responses, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const std::string n = name;
    const std::string status = n == "BadRequest"     ? "400"
                               : n == "Unauthorized" ? "401"
                               : n == "Forbidden"    ? "403"
                               : n == "NotFound"     ? "404"
                               : n == "Conflict"     ? "409"
                               : n == "TooLarge"     ? "413"
                               : n == "Infeasible"   ? "422"
                                                     : "503";
    responses[status] = response_ref(n);
  }
  return responses;
}

J operation(const std::string& id, const std::string& tag, const std::string& summary,
            const std::string& description, J security, J responses, J parameters = J::array(),
            J body = nullptr) {
  J op = {{"operationId", id},
          {"tags", J::array({tag})},
          {"summary", summary},
          {"description", description},
          {"security", std::move(security)}};
  if (!parameters.empty()) op["parameters"] = std::move(parameters);
  if (!body.is_null()) op["requestBody"] = std::move(body);
  op["responses"] = std::move(responses);
  return op;
}

std::vector<Operation> operations() {
  std::vector<Operation> ops;
  const auto add = [&ops](std::string path, std::string method, J spec) {
    ops.push_back({std::move(path), std::move(method), std::move(spec)});
  };

  // --- operations -----------------------------------------------------------------------------
  add("/healthz", "get",
      operation("getHealth", "operations", "Health check",
                "Cheap liveness check for load balancers: no store access, no computation. "
                "No token. 503 `draining` while the server shuts down.",
                kNoAuth,
                with_errors({{"200", json_response("Serving.", ref("Health"))}}, {"Draining"})));
  add("/metrics", "get",
      operation(
          "getMetrics", "operations", "Prometheus metrics",
          "Prometheus text exposition format 0.0.4: `waverley_http_requests_total{method, route, "
          "status}`, `waverley_http_request_duration_seconds{route}` (histogram), "
          "`waverley_jobs_queued`, `waverley_jobs_running`, `waverley_replan_duration_seconds` "
          "(histogram), `waverley_process_uptime_seconds`, `process_start_time_seconds`. Routes "
          "are the patterns of this document, never raw ids. Operator token (Prometheus: "
          "`authorization: {type: Bearer, credentials_file: ...}`).",
          kOperator,
          with_errors({{"200", json_response("Metrics.", {{"type", "string"}},
                                             "text/plain; version=0.0.4")}},
                      {"Unauthorized", "Forbidden"})));
  add("/openapi.json", "get",
      operation("getOpenApi", "operations", "This document",
                "The OpenAPI 3.1 description of every endpoint. No token: it describes the API "
                "and reveals no data.",
                kNoAuth, {{"200", json_response("OpenAPI 3.1 document.", {{"type", "object"}})}}));

  // --- missions -------------------------------------------------------------------------------
  add("/v1/missions", "post",
      operation(
          "createMission", "missions", "Create a mission and queue its planning",
          "Validates the mission (native JSON or GeoJSON) and the server limits before anything "
          "is stored, then queues a planning job. Vessels must be built-in presets, stored "
          "vessel profiles (POST /v1/vessels; copied into the stored mission) or inline objects.",
          kOperator,
          with_errors(
              {{"201", json_response("Stored and queued; Location: /v1/missions/{id}.",
                                     ref("MissionCreated"))}},
              {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge", "QueueFull"}),
          J::array(), json_body(ref("Mission"), "The mission.")));
  add("/v1/missions/{id}", "get",
      operation(
          "getMission", "missions", "Mission status",
          "Status, progress 0-1, the error of a failed mission and the current plan "
          "version. `?wait=S` (at most 60) blocks until ready or failed.",
          kOperator,
          with_errors({{"200", json_response("The status.", ref("MissionStatus"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
          J::array({kMissionId, query_param("wait", "Seconds to wait for ready/failed (<= 60).",
                                            {{"type", "number"}, {"minimum", 0}})})));
  add("/v1/missions/{id}/plan", "get",
      operation("getPlan", "missions", "The latest plan",
                "The latest plan version of the mission; 404 until it is planned.", kOperator,
                with_errors({{"200", json_response("The plan.", ref("Plan"))}},
                            {"Unauthorized", "Forbidden", "NotFound"}),
                J::array({kMissionId})));
  add("/v1/missions/{id}/vehicles/{vehicle}/plan", "get",
      operation(
          "getVehiclePlan", "missions", "One vehicle's plan",
          "The vehicle's part of the latest plan. Operators, and the vehicle token of "
          "`vehicle` (403 for any other vehicle).",
          kOperator,
          with_errors({{"200", json_response("The vehicle's plan.", ref("VehiclePlanResponse"))}},
                      {"Unauthorized", "Forbidden", "NotFound"}),
          J::array({kMissionId, kVehicleId})));

  // --- exports --------------------------------------------------------------------------------
  add("/v1/missions/{id}/plan.geojson", "get",
      operation("getPlanGeoJson", "exports", "The plan as GeoJSON",
                "RFC 7946 FeatureCollection ([lon, lat]): the home point, every task point "
                "(properties id, reward, kind, hold_s, vehicle, 1-based order, status "
                "planned|completed|skipped|unassigned) and one LineString per vehicle route, start "
                "-> tasks -> home "
                "(properties vehicle, tasks, reward, energy_mean_j, energy_std_j, budget_j, "
                "p_exceed_gaussian, p_exceed_scenarios). Foreign members mission and "
                "plan_version.",
                kOperator,
                with_errors({{"200", json_response("GeoJSON.", ref("GeoJsonFeatureCollection"),
                                                   "application/geo+json")}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({kMissionId, kVersionQuery})));
  add("/v1/missions/{id}/vehicles/{vehicle}/mission.plan", "get",
      operation("getVehicleQgcPlan", "exports", "The vehicle's route as a QGroundControl .plan",
                "QGroundControl plan file (fileType Plan, version 1; mission version 2, "
                "firmwareType 3 ArduPilot, vehicleType 11 surface boat): one "
                "MAV_CMD_NAV_WAYPOINT (16) per task in order, frame 3, params [hold s, "
                "acceptance radius m, 0, null, lat, lon, 0], then a waypoint at the mission home. "
                "Operators and the vehicle token of `vehicle`.",
                kOperator,
                with_errors({{"200", json_response("QGC plan.", ref("QgcPlan"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({kMissionId, kVehicleId, kVersionQuery})));

  // --- replan ---------------------------------------------------------------------------------
  add("/v1/missions/{id}/vehicles/{vehicle}/replan", "post",
      operation(
          "replanVehicle", "vehicles", "Replan a vehicle's remaining route",
          "The vehicle reports what it has done (request ℛ) and gets a new plan version "
          "for the rest. Idempotent on request_id: a retried request gets the same answer, "
          "not a second replan. A plan_version older than the version in which this "
          "vehicle's own route last changed (its route_version) gets 409; other vehicles' "
          "replans do not make it stale. energy_consumed_j, completed and skipped count "
          "from the mission start. "
          "Operators and the vehicle token of `vehicle`.",
          kOperator,
          with_errors({{"200", json_response("The new plan version.", ref("ReplanResponse"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "Conflict",
                       "TooLarge", "Infeasible", "QueueFull"}),
          J::array({kMissionId, kVehicleId}),
          json_body(ref("ReplanRequest"), "The replan request ℛ.")));

  // --- telemetry and events -------------------------------------------------------------------
  add("/v1/missions/{id}/vehicles/{vehicle}/telemetry", "post",
      operation("postTelemetry", "vehicles", "Post a batch of telemetry samples",
                "Stored before the acknowledgement. Operators (as a ground-station relay) and the "
                "vehicle token of `vehicle`.",
                kOperator,
                with_errors({{"200", json_response("Acknowledged.", ref("TelemetryAck"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge"}),
                J::array({kMissionId, kVehicleId}),
                json_body(ref("TelemetryBatch"), "The samples.")));
  add("/v1/missions/{id}/vehicles/{vehicle}/telemetry", "get",
      operation(
          "getTelemetry", "vehicles", "Read telemetry samples",
          "The vehicle's acknowledged samples, oldest first; `?since=T` only those after "
          "time T. Operators and the vehicle token of `vehicle`.",
          kOperator,
          with_errors({{"200", json_response("Samples.", ref("TelemetryPage"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
          J::array({kMissionId, kVehicleId,
                    query_param("since", "Only samples with t > since (s).", {{"type", "number"}}),
                    query_param("limit", "Samples per page (default 1000, at most 10000).",
                                {{"type", "integer"}, {"minimum", 1}})})));
  // --- operator commands ----------------------------------------------------------------------
  add("/v1/missions/{id}/vehicles/{vehicle}/commands", "post",
      operation("postCommand", "vehicles", "Give a vehicle an operator command",
                "pause, resume, goto (a target as lat/lon or x/y, optional hold_s) or "
                "return_home; the command takes precedence over the plan. Stored under the "
                "next seq of the vehicle (from 1) before the answer, and announced as a "
                "`command` event. Operator token only: a vehicle cannot command itself.",
                kOperator,
                with_errors({{"201", json_response("Stored.", ref("Command"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge"}),
                J::array({kMissionId, kVehicleId}),
                json_body(ref("CommandRequest"), "The command.")));
  add("/v1/missions/{id}/vehicles/{vehicle}/commands", "get",
      operation("getCommands", "vehicles", "Read a vehicle's operator commands",
                "The commands with seq > `after`, in seq order, at most 100 (`more` says there "
                "are further ones). The vehicle polls with `after` = the last seq it has seen. "
                "Operators and the vehicle token of `vehicle`.",
                kOperator,
                with_errors({{"200", json_response("Commands.", ref("CommandList"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({kMissionId, kVehicleId,
                          query_param("after", "Only commands with seq > after (default 0).",
                                      {{"type", "integer"}, {"minimum", 0}})})));
  add("/v1/missions/{id}/events", "get",
      operation("getMissionEvents", "missions", "Mission events (server-sent events)",
                "text/event-stream: status changes, plan versions, replans, telemetry and "
                "vehicle events of the mission, as `id: N` / `event: NAME` / `data: JSON` "
                "records, with heartbeats. Resumes after Last-Event-ID (or ?since=N); ?once=1 "
                "answers the events so far and closes. Open streams are capped (503 "
                "queue_full). Operator token.",
                kOperator,
                with_errors({{"200", json_response("An event stream.", {{"type", "string"}},
                                                   "text/event-stream")}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "QueueFull"}),
                J::array({kMissionId,
                          query_param("since", "Resume after this event id.",
                                      {{"type", "integer"}, {"minimum", 0}}),
                          query_param("once", "1: the events so far, then close.",
                                      {{"type", "string"}, {"enum", {"0", "1", "true", "false"}}}),
                          {{"name", "Last-Event-ID"},
                           {"in", "header"},
                           {"required", false},
                           {"description", "Set by a reconnecting EventSource; wins over ?since."},
                           {"schema", {{"type", "string"}}}}})));

  // --- vessel profiles ------------------------------------------------------------------------
  add("/v1/vessels", "post",
      operation(
          "storeVessel", "vessels", "Store a vessel profile",
          "Validates the vessel document as any vessel file (errors name the JSON pointer), and "
          "that the planner can allocate with it, then stores it under `?name` (default: its "
          "own `name`, which the stored copy then carries). Missions name it in "
          "vehicles[].vessel as they name a preset; it is copied into the mission when the "
          "mission is created. A profile never changes: the same name with the same vessel "
          "again is 200 `unchanged`, with another vessel 409, a preset's name 409. At most the "
          "server's max_vessel_profiles (413). Operator token.",
          kOperator,
          with_errors(
              {{"201", json_response("Stored; Location: /v1/vessels/{name}.", ref("VesselStored"))},
               {"200", json_response("Already stored, identical.", ref("VesselStored"))}},
              {"BadRequest", "Unauthorized", "Forbidden", "Conflict", "TooLarge"}),
          J::array({query_param("name",
                                "Profile name: 1-64 letters, digits, '.', '_', '-' (default: the "
                                "vessel's name).",
                                {{"type", "string"}})}),
          json_body(ref("Vessel"), "The vessel document.")));
  add("/v1/vessels", "get",
      operation("listVessels", "vessels", "The vessels missions may name",
                "The built-in presets and the stored profiles, by name. Operator token.", kOperator,
                with_errors({{"200", json_response("Vessels.", ref("VesselList"))}},
                            {"Unauthorized", "Forbidden"})));
  add("/v1/vessels/{name}", "get",
      operation("getVessel", "vessels", "One vessel document",
                "A preset or a stored profile, as a vessel file. Operator token.", kOperator,
                with_errors({{"200", json_response("The vessel.", ref("Vessel"))}},
                            {"Unauthorized", "Forbidden", "NotFound"}),
                J::array({path_param("name", "Preset or profile name.")})));

  // --- stateless tools ------------------------------------------------------------------------
  add("/v1/energy", "post",
      operation("computeEnergyMatrix", "tools", "Scenario matrix of a mission's vehicle",
                "The document `waverley energy` prints for the same mission: mean, std and "
                "skewness of every leg between home and the tasks, normality summary, timings, "
                "cruise speeds. Nothing is stored. Same limits as POST /v1/missions, and at most "
                "5e8 legs x samples (413 /planner/samples); one computation at a time per "
                "server (503 queue_full, Retry-After, when busy).",
                kOperator,
                with_errors({{"200", json_response("The matrix.", ref("EnergyMatrix"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge",
                             "QueueFull"}),
                J::array({query_param("vehicle", "Vehicle id or 0-based index (default 0).",
                                      {{"type", "string"}}),
                          query_param(
                              "scenarios", "1: include the scenario vectors scenarios_j[i][j][s].",
                              {{"type", "string"}, {"enum", {"0", "1", "true", "false"}}})}),
                json_body(ref("Mission"), "The mission.")));
  add("/v1/solve", "post",
      operation("solveInstance", "tools", "Team orienteering on a cost matrix",
                "The document `waverley solve INSTANCE.json` prints for the same instance. "
                "Nothing is stored. At most max_tasks + 1 nodes and max_vehicles budgets; "
                "time_limit at most the server's solver cap (413 above); one computation at a "
                "time per server (503 queue_full when busy).",
                kOperator,
                with_errors({{"200", json_response("The routes.", ref("SolveResult"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "TooLarge", "Infeasible",
                             "QueueFull"}),
                J::array({query_param("time_limit", "Wall-clock limit, s (default 2).",
                                      {{"type", "number"}, {"exclusiveMinimum", 0}}),
                          query_param("seed", "Random seed (default 1).",
                                      {{"type", "integer"}, {"minimum", 0}})}),
                json_body(ref("MatrixInstance"), "The instance.")));
  return ops;
}

J schemas() {
  J s;
  s["ErrorDetail"] = {
      {"type", "object"},
      {"required", {"code", "message"}},
      {"properties",
       {{"code",
         {{"type", "string"},
          {"enum",
           {"invalid_field", "missing_field", "parse_error", "unsupported", "not_found", "conflict",
            "too_large", "infeasible", "unauthorized", "forbidden", "method_not_allowed",
            "queue_full", "draining", "internal"}}}},
        {"message", string("Human-readable.")},
        {"field", string("JSON pointer (or ?param) of the offending input; may be empty.")}}}};
  s["Error"] = {{"type", "object"},
                {"description", "The one error shape; codes and statuses from protocol/error.hpp."},
                {"required", J::array({"error"})},
                {"properties", {{"error", ref("ErrorDetail")}}}};
  s["Health"] = {{"type", "object"}, {"properties", {{"status", {{"const", "ok"}}}}}};
  s["LatLon"] = {
      {"type", "object"},
      {"required", {"lat", "lon"}},
      {"properties", {{"lat", number("WGS-84 degrees.")}, {"lon", number("WGS-84 degrees.")}}}};
  s["Mission"] = {
      {"description",
       "A mission, native JSON or a GeoJSON FeatureCollection, in the format documented in "
       "protocol/include/waverley/protocol/mission_io.hpp and examples/missions/: home, "
       "vehicles (id, vessel preset, stored profile name or inline object, budget_j or "
       "reserve_fraction), tasks (id, "
       "position, reward, kind waypoint|hold, hold_s), environment, planner options."},
      {"type", "object"},
      {"properties",
       {{"version", integer("Protocol version (1).")},
        {"name", {{"type", "string"}}},
        {"type", {{"const", "FeatureCollection"}, {"description", "GeoJSON form only."}}},
        {"features", array_of({{"type", "object"}})},
        {"home", ref("LatLon")},
        {"vehicles", array_of({{"type", "object"},
                               {"required", J::array({"id"})},
                               {"properties",
                                {{"id", {{"type", "string"}}},
                                 {"vessel", {{"type", {"string", "object"}}}},
                                 {"budget_j", number("Usable energy, J.")},
                                 {"reserve_fraction", number("Battery reserve 0-1.")}}}})},
        {"tasks", array_of({{"type", "object"}})},
        {"environment", {{"type", "object"}}},
        {"planner",
         {{"type", "object"},
          {"properties",
           {{"samples", {{"type", "integer"}}},
            {"scenarios", {{"type", "integer"}}},
            {"route_scenarios", {{"type", "integer"}}},
            {"fill_attempts", {{"type", "integer"}}},
            {"mode", {{"enum", {"flight", "paper", "realistic"}}}},
            {"seed", {{"type", "integer"}}},
            {"time_limit_s", {{"type", "number"}}}}}}}}}};
  s["Vessel"] = {
      {"description",
       "A vessel file as in examples/vessels/ and protocol/include/waverley/protocol/vessel.hpp: "
       "hull (3-DOF rigid-body, added-mass and damping derivatives), thrusters with power "
       "curves and command maps, allocation configurations, hotel load, battery, control, "
       "uncertainty (group sigmas and an optional identified block: parameters and their "
       "log-space covariance) and provenance."},
      {"type", "object"},
      {"required",
       J::array({"name", "hull", "thrusters", "allocation", "hotel", "battery", "control"})},
      {"properties",
       {{"version", integer("Vessel format version (1).")},
        {"name", {{"type", "string"}}},
        {"description", {{"type", "string"}}},
        {"hull", {{"type", "object"}}},
        {"thrusters", array_of({{"type", "object"}})},
        {"allocation", {{"type", "object"}}},
        {"hotel", {{"type", "object"}}},
        {"battery", {{"type", "object"}}},
        {"control", {{"type", "object"}}},
        {"uncertainty",
         {{"type", "object"},
          {"properties",
           {{"added_mass_sigma", {{"type", "number"}}},
            {"damping_sigma", {{"type", "number"}}},
            {"power_curve_sigma", {{"type", "number"}}},
            {"identified",
             {{"type", "object"},
              {"required", J::array({"parameters", "covariance"})},
              {"properties",
               {{"parameters", array_of({{"type", "string"}})},
                {"covariance", matrix_of({{"type", "number"}})}}}}}}}}},
        {"provenance", {{"type", "object"}}}}}};
  s["VesselStored"] = {{"type", "object"},
                       {"required", J::array({"name", "status", "created"})},
                       {"properties",
                        {{"name", {{"type", "string"}}},
                         {"status", {{"enum", {"stored", "unchanged"}}}},
                         {"created", integer("Unix seconds the profile was first stored.")}}}};
  s["VesselList"] = {
      {"type", "object"},
      {"required", J::array({"vessels"})},
      {"properties",
       {{"vessels",
         array_of({{"type", "object"},
                   {"required", J::array({"name", "source"})},
                   {"properties",
                    {{"name", {{"type", "string"}}},
                     {"source", {{"enum", {"preset", "stored"}}}},
                     {"description", {{"type", "string"}}},
                     {"created", nullable(integer("Unix seconds; null for presets."))}}}})}}}};
  s["MissionCreated"] = {
      {"type", "object"},
      {"required", {"id", "status"}},
      {"properties", {{"id", {{"type", "string"}}}, {"status", {{"const", "queued"}}}}}};
  s["MissionStatus"] = {
      {"type", "object"},
      {"required", {"id", "status", "progress"}},
      {"properties",
       {{"id", {{"type", "string"}}},
        {"status", {{"enum", {"queued", "planning", "ready", "failed"}}}},
        {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
        {"error",
         {{"oneOf", J::array({{{"type", "null"}}, ref("ErrorDetail")})},
          {"description", "The {code, message, field} of a failed mission, else null."}}},
        {"plan_version", nullable(integer("Current plan version."))},
        {"created", integer("Unix seconds.")}}}};
  s["PlanTask"] = {
      {"description", "A visited task: its id, or an object with the id and its position."},
      {"oneOf",
       {{{"type", "string"}},
        {{"type", "object"},
         {"required", J::array({"id"})},
         {"properties",
          {{"id", {{"type", "string"}}},
           {"lat", number("WGS-84 degrees.")},
           {"lon", number("WGS-84 degrees.")},
           {"reward", {{"type", "number"}}},
           {"kind", {{"enum", {"waypoint", "hold"}}}}}}}}}};
  s["PlannedLeg"] = {{"type", "object"},
                     {"properties",
                      {{"from", {{"type", "string"}}},
                       {"to", {{"type", "string"}}},
                       {"mean_j", number("Expected leg energy, J.")},
                       {"std_j", number("Leg energy standard deviation, J.")}}}};
  s["Position"] = {{"type", "object"},
                   {"properties",
                    {{"lat", number("WGS-84 degrees.")},
                     {"lon", number("WGS-84 degrees.")},
                     {"x_m", number("Local metres east of home.")},
                     {"y_m", number("Local metres north of home.")}}}};
  s["OrderedTask"] = {{"type", "object"},
                      {"required", J::array({"id"})},
                      {"properties",
                       {{"id", {{"type", "string"}}},
                        {"lat", {{"type", "number"}}},
                        {"lon", {{"type", "number"}}},
                        {"x_m", {{"type", "number"}}},
                        {"y_m", {{"type", "number"}}},
                        {"reward", {{"type", "number"}}},
                        {"kind", {{"enum", {"waypoint", "hold"}}}},
                        {"hold_s", {{"type", "number"}}}}}};
  s["VehiclePlan"] = {
      {"type", "object"},
      {"required", {"id", "tasks"}},
      {"properties",
       {{"id", {{"type", "string"}}},
        {"budget_j", number("Energy budget the route was planned against, J.")},
        {"tasks", array_of(ref("PlanTask"))},
        {"ordered_tasks", array_of(ref("OrderedTask"))},
        {"legs", array_of(ref("PlannedLeg"))},
        {"reward", {{"type", "number"}}},
        {"energy_mean_j", number("Route energy mean μ_Hp, J.")},
        {"energy_std_j", number("Route energy standard deviation σ_Hp, J.")},
        {"p_exceed_gaussian", nullable(number("P(energy > budget), Gaussian sum."))},
        {"p_exceed_scenarios", nullable(number("P(energy > budget), from the scenarios."))},
        {"start", ref("Position")},
        {"home", ref("Position")},
        {"battery",
         {{"type", "object"},
          {"description", "H_b and its uncertainty, V_lim."},
          {"properties",
           {{"capacity_j", {{"type", "number"}}},
            {"capacity_std_j", {{"type", "number"}}},
            {"limit_voltage_v", {{"type", "number"}}}}}}},
        {"thresholds",
         {{"type", "object"},
          {"description", "Supervisor thresholds δ_b, δ_p, δ_t (negative: check disabled)."},
          {"properties",
           {{"delta_b", {{"type", "number"}}},
            {"delta_p", {{"type", "number"}}},
            {"delta_t", {{"type", "number"}}}}}}},
        {"replan_basis_j", number("μ_Hp of the initial route, the basis of energy_consumed_j.")},
        {"completed", array_of(string("Task id (after a replan)."))},
        {"skipped", array_of(string("Task id (after a replan)."))},
        {"route_version", integer("Plan version of this vehicle's latest route.")}}}};
  s["Plan"] = {{"type", "object"},
               {"required", {"vehicles", "plan_version"}},
               {"properties",
                {{"mission", {{"type", "string"}}},
                 {"status", {{"enum", {"optimal", "feasible", "time_limit", "infeasible"}}}},
                 {"method", {{"enum", {"top", "ordered", "sequential"}}}},
                 {"reward", {{"type", "number"}}},
                 {"reward_available", {{"type", "number"}}},
                 {"vehicles", array_of(ref("VehiclePlan"))},
                 {"unassigned", array_of({{"type", "string"}})},
                 {"matrix", {{"type", "object"}}},
                 {"timings", {{"type", "object"}}},
                 {"plan_version", integer("Plan version, from 1.")}}}};
  s["VehiclePlanResponse"] = {{"type", "object"},
                              {"properties",
                               {{"mission", {{"type", "string"}}},
                                {"plan_version", {{"type", "integer"}}},
                                {"status", {{"type", "string"}}},
                                {"method", {{"type", "string"}}},
                                {"vehicle", ref("VehiclePlan")}}}};
  s["ReplanRequest"] = {
      {"type", "object"},
      {"description", "ℛ of SPEC §3 \"Replan request\"."},
      {"required",
       {"request_id", "plan_version", "completed", "skipped", "location", "energy_consumed_j"}},
      {"properties",
       {{"request_id",
         {{"type", "string"},
          {"minLength", 1},
          {"maxLength", 128},
          {"description",
           "Client-chosen; a retry with the same id gets the same answer "
           "(Idempotent-Replay: true); reused with a different body: 409."}}},
        {"plan_version",
         {{"type", "integer"},
          {"minimum", 1},
          {"description", "The plan version the vehicle is executing; stale: 409."}}},
        {"completed", array_of(string("Task id done."))},
        {"skipped", array_of(string("Task id given up."))},
        {"task_energies",
         {{"type", "object"},
          {"description", "Measured energy per completed task id, J."},
          {"additionalProperties", {{"type", "number"}}}}},
        {"location",
         {{"type", "object"},
          {"description", "Where the vehicle is: {lat, lon} or local {x, y} metres."},
          {"properties",
           {{"lat", {{"type", "number"}}},
            {"lon", {{"type", "number"}}},
            {"x", {{"type", "number"}}},
            {"y", {{"type", "number"}}}}}}},
        {"energy_consumed_j",
         {{"type", "number"},
          {"minimum", 0},
          {"description", "Energy used since the mission start, J."}}}}}};
  s["ReplanResponse"] = {
      {"type", "object"},
      {"description", "The new plan version and the vehicle's new route."},
      {"required", {"plan_version", "vehicle"}},
      {"properties",
       {{"mission", {{"type", "string"}}},
        {"plan_version", {{"type", "integer"}}},
        {"status", {{"type", "string"}}},
        {"method", {{"type", "string"}}},
        {"vehicle", ref("VehiclePlan")},
        {"replan",
         {{"type", "object"},
          {"description", "request_id, budget_j, status, return_home, timings."}}}}}};
  s["TelemetrySample"] = {
      {"type", "object"},
      {"required", J::array({"t"})},
      {"additionalProperties", false},
      {"properties",
       {{"t", {{"type", "number"}, {"minimum", 0}, {"description", "Unix seconds."}}},
        {"lat", number("WGS-84 degrees (with lon).")},
        {"lon", number("WGS-84 degrees (with lat).")},
        {"x", number("Local metres east of home (with y).")},
        {"y", number("Local metres north of home (with x).")},
        {"heading_deg", number("Bow heading, degrees clockwise from true north.")},
        {"speed_mps", number("Speed over ground, m/s.")},
        {"power_w", number("Electrical power drawn, W.")},
        {"energy_j", number("Energy consumed since the mission start, J.")},
        {"survival",
         {{"type", {"object", "null"}},
          {"description", "Supervisor survival probabilities b, p, t (0-1 or null)."},
          {"properties",
           {{"b", {{"type", {"number", "null"}}}},
            {"p", {{"type", {"number", "null"}}}},
            {"t", {{"type", {"number", "null"}}}}}}}},
        {"mode", string("e.g. transit, hold, return, manual.")},
        {"task", nullable(string("The task being worked on."))},
        {"events",
         {{"type", "array"},
          {"maxItems", 100},
          {"items",
           {{"type", "object"},
            {"required", J::array({"kind"})},
            {"properties", {{"kind", {{"type", "string"}}}}}}}}}}}};
  s["TelemetryBatch"] = {
      {"type", "object"},
      {"required", J::array({"samples"})},
      {"additionalProperties", false},
      {"properties",
       {{"samples", {{"type", "array"}, {"maxItems", 3600}, {"items", ref("TelemetrySample")}}}}}};
  s["TelemetryPage"] = {{"type", "object"},
                        {"properties",
                         {{"samples", array_of(ref("TelemetrySample"))},
                          {"more",
                           {{"type", "boolean"},
                            {"description",
                             "More samples after these: ask again with "
                             "?since= the last t."}}}}}};
  s["TelemetryAck"] = {{"type", "object"},
                       {"description", "Sent after the samples are durable."},
                       {"properties",
                        {{"accepted", integer("New samples stored.")},
                         {"duplicates", integer("Samples already stored (same t), ignored.")},
                         {"last_t", nullable(number("Largest t in the batch."))}}}};
  const J kCommandNames = J::array({"pause", "resume", "goto", "return_home"});
  s["CommandRequest"] = {
      {"type", "object"},
      {"required", J::array({"command"})},
      {"additionalProperties", false},
      {"description",
       "goto needs exactly one target pair, lat/lon or x/y, within 50 km of home; the other "
       "commands take no other field."},
      {"properties",
       {{"command", {{"type", "string"}, {"enum", kCommandNames}}},
        {"lat", number("goto: target latitude, WGS-84 degrees (with lon).")},
        {"lon", number("goto: target longitude, WGS-84 degrees (with lat).")},
        {"x", number("goto: target, local metres east of home (with y).")},
        {"y", number("goto: target, local metres north of home (with x).")},
        {"hold_s",
         {{"type", "number"},
          {"minimum", 0},
          {"maximum", 86400},
          {"description", "goto: seconds to hold station at the target."}}}}}};
  s["Command"] = {{"type", "object"},
                  {"required", J::array({"seq", "command", "created_at"})},
                  {"description", "A stored command; a goto has both lat/lon and x/y."},
                  {"properties",
                   {{"seq", integer("Per vehicle and mission, from 1.")},
                    {"command", {{"type", "string"}, {"enum", kCommandNames}}},
                    {"lat", number("WGS-84 degrees.")},
                    {"lon", number("WGS-84 degrees.")},
                    {"x", number("Local metres east of home.")},
                    {"y", number("Local metres north of home.")},
                    {"hold_s", number("Seconds to hold at the target.")},
                    {"created_at", integer("Unix seconds when stored.")}}}};
  s["CommandList"] = {
      {"type", "object"},
      {"properties",
       {{"commands", array_of(ref("Command"))},
        {"more",
         {{"type", "boolean"},
          {"description", "More commands follow: ask again with ?after= the last seq."}}}}}};
  s["EnergyMatrix"] = {{"type", "object"},
                       {"properties",
                        {{"nodes", array_of({{"type", "object"}})},
                         {"mean_j", matrix_of({{"type", "number"}})},
                         {"std_j", matrix_of({{"type", "number"}})},
                         {"skewness", matrix_of({{"type", "number"}})},
                         {"samples", {{"type", "integer"}}},
                         {"scenarios", {{"type", "integer"}}},
                         {"scenarios_j", {{"description", "With ?scenarios=1: [i][j][s], J."}}},
                         {"normality", {{"type", "object"}}},
                         {"timings", {{"type", "object"}}},
                         {"vehicle", {{"type", "string"}}},
                         {"vessel", {{"type", "string"}}},
                         {"mode", {{"enum", {"paper", "realistic"}}}},
                         {"seed", {{"type", "integer"}}},
                         {"cruise_speed_mps", {{"type", "number"}}},
                         {"optimal_cruise_speed", {{"type", "object"}}}}}};
  s["MatrixInstance"] = {{"type", "object"},
                         {"required", {"start", "end", "rewards", "budgets", "cost"}},
                         {"additionalProperties", false},
                         {"properties",
                          {{"start", integer("Start node.")},
                           {"end", integer("End node.")},
                           {"rewards", array_of({{"type", "number"}, {"minimum", 0}})},
                           {"budgets", array_of({{"type", "number"}, {"minimum", 0}})},
                           {"cost",
                            {{"description", "Square matrix, row = from; diagonal ignored."},
                             {"type", "array"},
                             {"items", array_of({{"type", "number"}, {"minimum", 0}})}}}}}};
  s["SolveResult"] = {
      {"type", "object"},
      {"properties",
       {{"reward", {{"type", "number"}}},
        {"routes", matrix_of({{"type", "integer"}})},
        {"seconds", {{"type", "number"}}},
        {"status", {{"enum", {"optimal", "feasible", "time_limit", "infeasible"}}}}}}};
  s["GeoJsonFeatureCollection"] = {{"type", "object"},
                                   {"description", "RFC 7946; coordinates [lon, lat]."},
                                   {"required", {"type", "features"}},
                                   {"properties",
                                    {{"type", {{"const", "FeatureCollection"}}},
                                     {"features", array_of({{"type", "object"}})},
                                     {"mission", {{"type", "string"}}},
                                     {"plan_version", {{"type", "integer"}}}}}};
  s["QgcPlan"] = {{"type", "object"},
                  {"description", "QGroundControl plan file."},
                  {"required", {"fileType", "version", "mission"}},
                  {"properties",
                   {{"fileType", {{"const", "Plan"}}},
                    {"version", {{"const", 1}}},
                    {"groundStation", {{"type", "string"}}},
                    {"mission", {{"type", "object"}}},
                    {"geoFence", {{"type", "object"}}},
                    {"rallyPoints", {{"type", "object"}}}}}};
  return s;
}

J responses() {
  const auto error = [](const std::string& description) {
    return json_response(description, ref("Error"));
  };
  return {{"BadRequest", error("Invalid input; `field` names it.")},
          {"Unauthorized", error("No or unknown token (WWW-Authenticate: Bearer).")},
          {"Forbidden", error("Valid token, but not for this resource.")},
          {"NotFound", error("No such mission, vehicle, plan or vessel.")},
          {"Conflict", error("A state conflict: a stale plan_version, or a vessel profile name "
                             "that is taken.")},
          {"TooLarge", error("Body or mission over the server's limits; `field` names it.")},
          {"Infeasible", error("No feasible answer.")},
          {"QueueFull", error("Busy: retry later.")},
          {"Draining", error("Shutting down.")}};
}

}  // namespace

nlohmann::ordered_json openapi_document() {
  J paths = J::object();
  for (auto& op : operations()) paths[op.path][op.method] = std::move(op.spec);
  return {{"openapi", "3.1.0"},
          {"info",
           {{"title", "waverley planning server"},
            {"version", "1"},
            {"description",
             "Energy-aware mission planning for small electric autonomous surface vehicles (issue "
             "4). JSON throughout; lat/lon are WGS-84 degrees and field names say the order. Every "
             "error is {\"error\": {\"code\", \"message\", \"field\"}}. Bearer tokens: `operator` "
             "does everything; a `vehicle` token only what concerns its own vehicle (operations "
             "that say so)."}}},
          {"servers", J::array({{{"url", "/"}}})},
          {"security", kOperator},
          {"tags", J::array({{{"name", "operations"}},
                             {{"name", "missions"}},
                             {{"name", "exports"}},
                             {{"name", "vehicles"}},
                             {{"name", "vessels"}},
                             {{"name", "tools"}}})},
          {"paths", paths},
          {"components",
           {{"securitySchemes",
             {{"bearerAuth",
               {{"type", "http"},
                {"scheme", "bearer"},
                {"description",
                 "A token from the server's tokens file (role operator or vehicle)."}}}}},
            {"schemas", schemas()},
            {"responses", responses()}}}};
}

}  // namespace waverley::server
