// OpenAPI component schemas of what vehicles (and operators for them) send and read: the
// replan request and answer, telemetry batches and pages, operator commands.
#include "openapi_builders.hpp"

#include "waverley/protocol/telemetry.hpp"

namespace waverley::server::openapi {
namespace {

void add_replan(J& s) {
  s["ReplanRequest"] = with_description(
      object(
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
           {"task_energies", map_of(number(), "Measured energy per completed task id, J.")},
           {"location",
            with_description(
                object({{"lat", number()}, {"lon", number()}, {"x", number()}, {"y", number()}}, {},
                       true),
                "Where the vehicle is: {lat, lon} or local {x, y} m.")},
           {"energy_consumed_j",
            {{"type", "number"},
             {"minimum", 0},
             {"description", "Energy used since the mission start, J."}}}},
          {"request_id", "plan_version", "completed", "skipped", "location", "energy_consumed_j"},
          true),
      "ℛ of SPEC §3 \"Replan request\".");
  const J figures =
      object({{"request_id", string()},
              {"budget_j", number("replan_basis_j - energy_consumed_j, J.")},
              {"energy_consumed_j", number()},
              {"replan_basis_j", number()},
              {"status", {{"enum", {"optimal", "feasible", "time_limit", "infeasible"}}}},
              {"return_home", boolean("The route goes straight home.")},
              {"at_node", nullable(string("The node the vehicle stands on, else null."))},
              {"row_samples", integer("Draws of the legs from the location.")},
              {"row_s", number()},
              {"solve_s", number()},
              {"time_limit_s", number()},
              {"total_s", number()}},
             {"request_id", "budget_j", "status", "return_home"}, true);
  s["ReplanResponse"] = with_description(object({{"mission", string()},
                                                 {"plan_version", integer()},
                                                 {"status", string("The plan's solver status.")},
                                                 {"method", string()},
                                                 {"vehicle", ref("VehiclePlan")},
                                                 {"replan", figures}},
                                                {"plan_version", "vehicle", "replan"}, true),
                                         "The new plan version and the vehicle's new route.");
}

void add_telemetry(J& s) {
  const J probability = {{"type", {"number", "null"}}, {"minimum", 0}, {"maximum", 1}};
  s["TelemetrySample"] =
      object({{"t", {{"type", "number"}, {"minimum", 0}, {"description", "Unix seconds."}}},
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
                {"properties", {{"b", probability}, {"p", probability}, {"t", probability}}},
                {"additionalProperties", false}}},
              {"mode", string("e.g. transit, hold, return, manual.")},
              {"task", nullable(string("The task being worked on."))},
              {"events",
               {{"type", "array"},
                {"maxItems", protocol::kMaxEventsPerSample},
                {"items", with_description(object({{"kind", string()}}, {"kind"}),
                                           "A vehicle event: kind and free fields.")}}}},
             {"t"}, true);
  s["TelemetryBatch"] = object({{"samples",
                                 {{"type", "array"},
                                  {"maxItems", protocol::kMaxTelemetryBatch},
                                  {"items", ref("TelemetrySample")}}}},
                               {"samples"}, true);
  s["TelemetryPage"] =
      object({{"samples", array_of(ref("TelemetrySample"))},
              {"more", boolean("More samples after these: ask again with ?since= the last t.")}},
             {"samples", "more"}, true);
  s["TelemetryAck"] =
      with_description(object({{"accepted", integer("New samples stored.")},
                               {"duplicates", integer("Samples already stored (same t), ignored.")},
                               {"last_t", nullable(number("Largest t in the batch."))}},
                              {"accepted", "duplicates", "last_t"}, true),
                       "Sent after the samples are durable.");
}

}  // namespace

void add_vehicle_schemas(J& s) {
  add_replan(s);
  add_telemetry(s);
  const J names = J::array({"pause", "resume", "goto", "return_home"});
  s["CommandRequest"] = with_description(
      object({{"command", {{"type", "string"}, {"enum", names}}},
              {"lat", number("goto: target latitude, WGS-84 degrees (with lon).")},
              {"lon", number("goto: target longitude, WGS-84 degrees (with lat).")},
              {"x", number("goto: target, local metres east of home (with y).")},
              {"y", number("goto: target, local metres north of home (with x).")},
              {"hold_s",
               {{"type", "number"},
                {"minimum", 0},
                {"maximum", 86400},
                {"description", "goto: seconds to hold station at the target."}}}},
             {"command"}, true),
      "goto needs exactly one target pair, lat/lon or x/y, within 50 km of home; the other "
      "commands take no other field.");
  s["Command"] = with_description(object({{"seq", integer("Per vehicle and mission, from 1.")},
                                          {"command", {{"type", "string"}, {"enum", names}}},
                                          {"lat", number("WGS-84 degrees.")},
                                          {"lon", number("WGS-84 degrees.")},
                                          {"x", number("Local metres east of home.")},
                                          {"y", number("Local metres north of home.")},
                                          {"hold_s", number("Seconds to hold at the target.")},
                                          {"created_at", integer("Unix seconds when stored.")}},
                                         {"seq", "command", "created_at"}, true),
                                  "A stored command; a goto has both lat/lon and x/y.");
  s["CommandList"] =
      object({{"commands", array_of(ref("Command"))},
              {"more", boolean("More commands follow: ask again with ?after= the last seq.")}},
             {"commands", "more"}, true);
}

}  // namespace waverley::server::openapi
