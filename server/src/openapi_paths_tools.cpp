// OpenAPI paths of the stored vessel profiles and the stateless tools (/v1/energy, /v1/solve).
#include "openapi_builders.hpp"

namespace waverley::server::openapi {
namespace {

void add_vessel_paths(J& paths) {
  add(paths, "/v1/vessels", "post",
      operation(
          "storeVessel", "vessels", "Store a vessel profile",
          "Validates the vessel document as any vessel file (errors name the JSON pointer), and "
          "that the planner can allocate with it, then stores it under `?name` (default: its "
          "own `name`, which the stored copy then carries). Missions name it in "
          "vehicles[].vessel as they name a preset; it is copied into the mission when the "
          "mission is created. A profile never changes: the same name with the same vessel "
          "again is 200 `unchanged`, with another vessel 409, a preset's name 409. At most the "
          "server's max_vessel_profiles (413). Operator token.",
          with_errors(
              {{"201", json_response("Stored; Location: /v1/vessels/{name}.", ref("VesselStored"))},
               {"200", json_response("Already stored, identical.", ref("VesselStored"))}},
              {"BadRequest", "Unauthorized", "Forbidden", "Conflict", "TooLarge"}),
          J::array({query_param("name",
                                "Profile name: 1-64 letters, digits, '.', '_', '-' (default: the "
                                "vessel's name).",
                                {{"type", "string"}})}),
          json_body(ref("Vessel"), "The vessel document.")));
  add(paths, "/v1/vessels", "get",
      operation("listVessels", "vessels", "The vessels missions may name",
                "The built-in presets and the stored profiles, by name. Operator token.",
                with_errors({{"200", json_response("Vessels.", ref("VesselList"))}},
                            {"Unauthorized", "Forbidden"})));
  add(paths, "/v1/vessels/{name}", "get",
      operation("getVessel", "vessels", "One vessel document",
                "A preset or a stored profile, as a vessel file. Operator token.",
                with_errors({{"200", json_response("The vessel.", ref("Vessel"))}},
                            {"Unauthorized", "Forbidden", "NotFound"}),
                J::array({path_param("name", "Preset or profile name.")})));
}

void add_solver_paths(J& paths) {
  add(paths, "/v1/energy", "post",
      operation("computeEnergyMatrix", "tools", "Scenario matrix of a mission's vehicle",
                "The document `waverley energy` prints for the same mission: mean, std and "
                "skewness of every leg between home and the tasks, normality summary, timings, "
                "cruise speeds. Nothing is stored. Same limits as POST /v1/missions, and at most "
                "5e8 legs x samples (413 /planner/samples); one computation at a time per "
                "server (503 queue_full, Retry-After, when busy).",
                with_errors({{"200", json_response("The matrix.", ref("EnergyMatrix"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "NotFound", "TooLarge",
                             "QueueFull"}),
                J::array({query_param("vehicle", "Vehicle id or 0-based index (default 0).",
                                      {{"type", "string"}}),
                          flag_query("scenarios",
                                     "1: include the scenario vectors scenarios_j[i][j][s].")}),
                json_body(ref("Mission"), "The mission (native JSON or GeoJSON).", true)));
  add(paths, "/v1/solve", "post",
      operation("solveInstance", "tools", "Team orienteering on a cost matrix",
                "The document `waverley solve INSTANCE.json` prints for the same instance. "
                "Nothing is stored. At most max_tasks + 1 nodes and max_vehicles budgets; "
                "time_limit at most the server's solver cap (413 above); one computation at a "
                "time per server (503 queue_full when busy).",
                with_errors({{"200", json_response("The routes.", ref("SolveResult"))}},
                            {"BadRequest", "Unauthorized", "Forbidden", "TooLarge", "Infeasible",
                             "QueueFull"}),
                J::array({query_param("time_limit", "Wall-clock limit, s (default 2).",
                                      {{"type", "number"}, {"exclusiveMinimum", 0}}),
                          query_param("seed", "Random seed (default 1).",
                                      {{"type", "integer"}, {"minimum", 0}})}),
                json_body(ref("MatrixInstance"), "The instance.")));
}

}  // namespace

void add_tool_paths(J& paths) {
  add_vessel_paths(paths);
  add_solver_paths(paths);
}

}  // namespace waverley::server::openapi
