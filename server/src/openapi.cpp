// The API description, written by hand from issue 4 and the handlers: paths exactly as
// registered (ServerContext::route), parameters, bodies, responses and the security of each
// operation. Adding a route without an entry fails tests/server/openapi_test.cpp, and every
// answer the server tests receive is validated against this document
// (tests/server/openapi_validator.hpp). The paths and schemas live by domain in
// openapi_paths_*.cpp and openapi_schemas_*.cpp; this file assembles them.
#include "waverley/server/openapi.hpp"

#include "openapi_builders.hpp"

#include <string>

namespace waverley::server {
namespace openapi {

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
  // QueueFull's description names draining too; both are the one error shape.
  if (!responses.contains("503")) responses["503"] = response_ref("Draining");
  return responses;
}

J operation(const std::string& id, const std::string& tag, const std::string& summary,
            const std::string& description, J responses, J parameters, J body) {
  J op = {{"operationId", id},
          {"tags", J::array({tag})},
          {"summary", summary},
          {"description", description},
          {"security", operator_security()}};
  if (!parameters.empty()) op["parameters"] = std::move(parameters);
  if (!body.is_null()) op["requestBody"] = std::move(body);
  op["responses"] = std::move(responses);
  return op;
}

namespace {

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
          {"QueueFull", error("Busy (`queue_full`), or shutting down (`draining`): retry after "
                              "Retry-After seconds.")},
          {"Draining", error("Shutting down (`draining`): retry after Retry-After seconds.")}};
}

const char* const kDescription =
    "Energy-aware mission planning for small electric autonomous surface vehicles (issue 4). "
    "JSON throughout; lat/lon are WGS-84 degrees and field names say the order; numbers are "
    "printed in shortest round-trip form. Every error is {\"error\": {\"code\", \"message\", "
    "\"field\"}}. Bearer tokens: `operator` does everything; a `vehicle` token only what "
    "concerns its own vehicle (operations that say so). OPTIONS on any path answers 204 with "
    "`Allow` (the methods of that path; 404 for unknown paths), without a token. CORS is off "
    "unless the server is started with --cors-origin ORIGIN: then every answer and preflight "
    "carries Access-Control-Allow-Origin (and -Methods, -Headers: Authorization, Content-Type, "
    "Last-Event-ID; -Expose-Headers).";

}  // namespace
}  // namespace openapi

nlohmann::ordered_json openapi_document() {
  using namespace openapi;
  J paths = J::object();
  add_ops_paths(paths);
  add_mission_paths(paths);
  add_export_paths(paths);
  add_vehicle_paths(paths);
  add_tool_paths(paths);
  J schemas = J::object();
  add_common_schemas(schemas);
  add_mission_schemas(schemas);
  add_vessel_schemas(schemas);
  add_plan_schemas(schemas);
  add_vehicle_schemas(schemas);
  add_tool_schemas(schemas);
  return {
      {"openapi", "3.1.0"},
      {"info",
       {{"title", "waverley planning server"}, {"version", "1"}, {"description", kDescription}}},
      {"servers", J::array({{{"url", "/"}}})},
      {"security", operator_security()},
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
        {"schemas", schemas},
        {"responses", responses()}}}};
}

}  // namespace waverley::server
