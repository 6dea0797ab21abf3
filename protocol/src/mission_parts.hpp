// Pieces of mission parsing shared by the native and the GeoJSON readers.
#pragma once

#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <optional>
#include <string>
#include <vector>

namespace waverley::protocol::detail {

// {"lat", "lon"} with range checks.
LatLon parse_latlon(ObjectReader& o);
// Positions farther than this from home are rejected (see check_mission_radius).
inline constexpr double kMaxMissionRadiusM = 100'000.0;
void check_mission_radius(LocalPoint p, const std::string& path);

// Projects a WGS-84 point; errors (cannot project, or farther than kMaxMissionRadiusM from
// home) name `path`.
Position make_position(LatLon geo, const LocalFrame& frame, const std::string& path);
// {"lat", "lon"} or {"east_m", "north_m"} (local metres about home).
Position parse_position(const JsonReader& r, const LocalFrame& frame);

// Reads "reward", "kind" and "hold_s" of a task from `o` (the caller reads id and position).
void parse_task_details(ObjectReader& o, Task& task);
// Unique task ids, none "home"; id_paths[i] is the pointer of tasks[i]'s id.
void check_task_ids(const std::vector<Task>& tasks, const std::vector<std::string>& id_paths);

// `vehicles` may be absent (then options.default_vessel supplies one vehicle, or the error
// names `missing_path`).
std::vector<Vehicle> parse_vehicles(const std::optional<JsonReader>& vehicles,
                                    const std::string& missing_path, const LocalFrame& frame,
                                    const MissionParseOptions& options);
Environment parse_environment(const JsonReader& r);
PlannerOptions parse_planner(const JsonReader& r);
// What both formats end with: vehicles, ordered, environment and planner, then finish().
void parse_mission_settings(ObjectReader& o, const LocalFrame& frame,
                            const MissionParseOptions& options, Mission& m);
void check_version(const JsonReader& r);

// The two document formats (see mission_io.hpp); parse_mission picks one by the "type" member.
Mission parse_native_mission(const JsonReader& root, const MissionParseOptions& options);
Mission parse_geojson_mission(const JsonReader& root, const MissionParseOptions& options);

// The vehicle, environment and planner parts of to_json(Mission), shared by both writers.
nlohmann::json vehicles_to_json(const std::vector<Vehicle>& vehicles);
nlohmann::json environment_to_json(const Environment& e);
nlohmann::json planner_to_json(const PlannerOptions& p);
nlohmann::json latlon_to_json(LatLon p);

}  // namespace waverley::protocol::detail
