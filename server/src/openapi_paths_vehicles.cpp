// OpenAPI paths of what vehicles (and operators for them) send and read: replans, telemetry
// and operator commands.
#include "openapi_builders.hpp"

namespace waverley::server::openapi {
namespace {

void add_replan_and_telemetry_paths(J& paths) {
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/replan", "post",
      operation(
          "replanVehicle", "vehicles", "Replan a vehicle's remaining route",
          "The vehicle reports what it has done (request ℛ) and gets a new plan version "
          "for the rest. Idempotent on request_id: a retried request gets the same answer, "
          "not a second replan. A plan_version older than the version in which this "
          "vehicle's own route last changed (its route_version) gets 409; other vehicles' "
          "replans do not make it stale. energy_consumed_j, completed and skipped count "
          "from the mission start. "
          "Operators and the vehicle token of `vehicle`.",
          with_errors({{"200", json_response("The new plan version.", ref("ReplanResponse"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "Conflict",
                       "TooLarge", "Infeasible", "QueueFull"}),
          vehicle_params(), json_body(ref("ReplanRequest"), "The replan request ℛ.")));

  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/telemetry", "post",
      operation("postTelemetry", "vehicles", "Post a batch of telemetry samples",
                "Stored before the acknowledgement. Operators (as a ground-station relay) and the "
                "vehicle token of `vehicle`.",
                with_errors({{"200", json_response("Acknowledged.", ref("TelemetryAck"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge"}),
                vehicle_params(), json_body(ref("TelemetryBatch"), "The samples.")));
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/telemetry", "get",
      operation(
          "getTelemetry", "vehicles", "Read telemetry samples",
          "The vehicle's acknowledged samples, oldest first; `?since=T` only those after "
          "time T. Operators and the vehicle token of `vehicle`.",
          with_errors({{"200", json_response("Samples.", ref("TelemetryPage"))}},
                      {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
          J::array({mission_id(), vehicle_id(),
                    query_param("since", "Only samples with t > since (s).", {{"type", "number"}}),
                    query_param("limit", "Samples per page (default 1000, at most 10000).",
                                {{"type", "integer"}, {"minimum", 1}})})));
}

void add_command_paths(J& paths) {
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/commands", "post",
      operation("postCommand", "vehicles", "Give a vehicle an operator command",
                "pause, resume, goto (a target as lat/lon or x/y, optional hold_s) or "
                "return_home; the command takes precedence over the plan. Stored under the "
                "next seq of the vehicle (from 1) before the answer, and announced as a "
                "`command` event. Operator token only: a vehicle cannot command itself.",
                with_errors({{"201", json_response("Stored.", ref("Command"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge"}),
                vehicle_params(), json_body(ref("CommandRequest"), "The command.")));
  add(paths, "/v1/missions/{id}/vehicles/{vehicle}/commands", "get",
      operation("getCommands", "vehicles", "Read a vehicle's operator commands",
                "The commands with seq > `after`, in seq order, at most 100 (`more` says there "
                "are further ones). The vehicle polls with `after` = the last seq it has seen. "
                "Operators and the vehicle token of `vehicle`.",
                with_errors({{"200", json_response("Commands.", ref("CommandList"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound"}),
                J::array({mission_id(), vehicle_id(),
                          query_param("after", "Only commands with seq > after (default 0).",
                                      {{"type", "integer"}, {"minimum", 0}})})));
}

}  // namespace

void add_vehicle_paths(J& paths) {
  add_replan_and_telemetry_paths(paths);
  add_command_paths(paths);
}

}  // namespace waverley::server::openapi
