// The building blocks of the OpenAPI document (openapi.cpp): short constructors for the JSON
// Schema and OpenAPI objects that every openapi_paths_*.cpp and openapi_schemas_*.cpp file
// writes, so that the domain files read as data. Each domain file adds its paths or its
// component schemas through the functions declared at the end.
#pragma once

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <utility>

namespace waverley::server::openapi {

using J = nlohmann::ordered_json;

inline J ref(const std::string& schema) { return {{"$ref", "#/components/schemas/" + schema}}; }
inline J response_ref(const std::string& name) {
  return {{"$ref", "#/components/responses/" + name}};
}
inline J array_of(J items) { return {{"type", "array"}, {"items", std::move(items)}}; }
inline J typed(const char* type, const std::string& description = {}) {
  J s = {{"type", type}};
  if (!description.empty()) s["description"] = description;
  return s;
}
inline J number(const std::string& description = {}) { return typed("number", description); }
inline J integer(const std::string& description = {}) { return typed("integer", description); }
inline J string(const std::string& description = {}) { return typed("string", description); }
inline J boolean(const std::string& description = {}) { return typed("boolean", description); }
// OpenAPI 3.1 (JSON Schema 2020-12) says "may be null" with a type array, not `nullable`.
inline J nullable(J schema) {
  J s = std::move(schema);
  s["type"] = J::array({s["type"], "null"});
  return s;
}
inline J matrix_of(J item) { return array_of(array_of(std::move(item))); }
// An object with these properties, the `required` ones among them; further keys allowed
// unless `closed`.
inline J object(J properties, std::initializer_list<const char*> required = {},
                bool closed = false) {
  J s = {{"type", "object"}};
  if (required.size() > 0) {
    s["required"] = J::array();
    for (const char* r : required) s["required"].push_back(r);
  }
  s["properties"] = std::move(properties);
  if (closed) s["additionalProperties"] = false;
  return s;
}
// A JSON object used as a map: any key, every value of `values`' schema.
inline J map_of(J values, const std::string& description) {
  return {{"type", "object"}, {"description", description}, {"additionalProperties", values}};
}
inline J with_description(J schema, const std::string& description) {
  schema["description"] = description;
  return schema;
}

// The media types the server reads JSON bodies as (it parses the body whatever the type says,
// but these are the ones clients are meant to send).
inline J json_body(J schema, const std::string& description, bool geojson = false) {
  J content = {{"application/json", {{"schema", schema}}}};
  if (geojson) content["application/geo+json"] = {{"schema", schema}};
  return {{"required", true}, {"description", description}, {"content", std::move(content)}};
}
inline J json_response(const std::string& description, J schema,
                       const std::string& type = "application/json") {
  return {{"description", description}, {"content", {{type, {{"schema", std::move(schema)}}}}}};
}

inline J path_param(const std::string& name, const std::string& description) {
  return {{"name", name},
          {"in", "path"},
          {"required", true},
          {"description", description},
          {"schema", {{"type", "string"}}}};
}
inline J query_param(const std::string& name, const std::string& description, J schema) {
  return {{"name", name},
          {"in", "query"},
          {"required", false},
          {"description", description},
          {"schema", std::move(schema)}};
}
inline J mission_id() { return path_param("id", "Mission id (as returned by POST /v1/missions)."); }
inline J vehicle_id() { return path_param("vehicle", "Vehicle id within the mission."); }
inline J version_query() {
  return query_param("version", "Plan version to export (default: the latest).",
                     {{"type", "integer"}, {"minimum", 1}});
}
inline J flag_query(const std::string& name, const std::string& description) {
  return query_param(name, description,
                     {{"type", "string"}, {"enum", {"0", "1", "true", "false"}}});
}

inline J operator_security() { return J::array({{{"bearerAuth", J::array()}}}); }
inline J vehicle_params() { return J::array({mission_id(), vehicle_id()}); }

// The standard error responses an operation may give, by name (components/responses). Every
// operation also gets 503 `draining`: while the server shuts down every request gets it.
J with_errors(J responses, std::initializer_list<const char*> names);

// An operation behind a bearer token (every one but two; see without_token).
J operation(const std::string& id, const std::string& tag, const std::string& summary,
            const std::string& description, J responses, J parameters = J::array(),
            J body = nullptr);
// The health check and this document: no token (an empty security requirement).
inline J without_token(J op) {
  op["security"] = J::array();
  return op;
}

inline void add(J& paths, const char* path, const char* method, J spec) {
  paths[path][method] = std::move(spec);
}

// paths[path][method] for each domain (openapi_paths_*.cpp).
void add_ops_paths(J& paths);      // healthz, metrics, openapi.json
void add_mission_paths(J& paths);  // missions, plans, events
void add_export_paths(J& paths);   // plan.geojson, mission.plan
void add_vehicle_paths(J& paths);  // replan, telemetry, commands
void add_tool_paths(J& paths);     // vessels, energy, solve
// components/schemas for each domain (openapi_schemas_*.cpp).
void add_common_schemas(J& s);   // errors, health, positions, the OpenAPI document itself
void add_mission_schemas(J& s);  // missions as sent and their status
void add_vessel_schemas(J& s);   // vessel documents and stored profiles
void add_plan_schemas(J& s);     // plan, vehicle plan, replan
void add_vehicle_schemas(J& s);  // telemetry, commands
void add_tool_schemas(J& s);     // energy matrix, solver, exports

}  // namespace waverley::server::openapi
