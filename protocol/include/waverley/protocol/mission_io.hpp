// JSON <-> protocol types, with validation in one place. Every error is a waverley::Error whose
// field() is the JSON pointer that failed and whose message says what was expected, e.g.
// "/tasks/3/position/lat: expected a number in [-90, 90]". Unknown keys are rejected with a
// "did you mean" suggestion, because a misspelt optional key (say "knd") would otherwise be
// silently ignored.
//
// Native mission JSON (version 1):
//   {
//     "version": 1,                                   required
//     "name": "medium",                               optional
//     "home": {"lat": -41.431043, "lon": 147.188485}, required; origin of the local frame
//     "vehicles": [{                                  optional (see default_vessel)
//       "id": "asv-1",
//       "vessel": "waverley-asv" | "path/to.json" | {inline vessel, as parse_vessel},
//       "vessel_ref": "waverley-asv",                 only beside an inline vessel (provenance)
//       "budget_j": 150000 | "reserve_fraction": 0.3, exactly one of the two, of the
//                                                   energy in the battery at launch
//       "state_of_charge": 0.4,                       optional, (0, 1], default 1: the
//                                                   battery's charge at launch
//       "start": {"lat", "lon"} | {"east_m", "north_m"},  optional, default home
//       "cruise_speed_mps": 0.7                       optional, within the vessel's speed range
//     }],
//     "tasks": [{
//       "id": "t1",                                   unique, not "home"
//       "position": {"lat", "lon"} | {"east_m", "north_m"},  local metres about home (UTM grid);
//                                                   within 100 km of home
//       "reward": 5,                                  >= 0
//       "kind": "waypoint" | "hold",                  optional, default "waypoint"
//       "hold_s": 30                                  required for "hold", forbidden otherwise
//     }],
//     "ordered": false,                               optional: visit tasks in the listed order
//     "environment": {"wind": {"speed_mps", "from_deg", "gust_mps"},
//                     "current": {"speed_mps", "to_deg"},
//                     "wind_speed_sigma", "wind_direction_sigma_deg",
//                     "current_speed_sigma", "current_direction_sigma_deg"},  all optional;
//                     directions in degrees from north (the UTM grid north of the local
//                     frame differs by the meridian convergence, 0.12 deg at the trial datum)
//     "planner": {"mode": "flight" (default) | "paper" | "realistic", "samples", "scenarios",
//                 "route_scenarios", "fill_attempts", "seed", "threads",
//                 "time_limit_s", "risk": {"mode": "expected" | "gaussian" | "scenarios",
//                 "alpha"}, "delta_b", "delta_p", "delta_t", "expected_turn_rad"}  all optional
//   }
//
// GeoJSON mission (RFC 7946 FeatureCollection):
//   - every feature is a Point, coordinates [lon, lat] or [lon, lat, altitude] (altitude ignored);
//   - exactly one feature has properties {"home": true}: the rendezvous. It takes no task
//     properties; its optional "id" must be "home";
//   - every other feature is a task: properties "id" (string or integer; the feature's own "id"
//     member is used when properties have none), "reward", "kind", "hold_s" as in the native
//     format; tasks keep the order of the features (which matters with "ordered": true);
//   - foreign members at the top level: "version", "name", "ordered", "vehicles",
//     "environment", "planner", in the same form as the native format (a vehicle "start" is
//     an object {"lat", "lon"} or {"east_m", "north_m"}, not a GeoJSON geometry). "bbox" is
//     accepted and ignored; a "crs" member (GeoJSON 2008) is accepted only when it names
//     WGS-84 (CRS84 / EPSG:4326).
//   - properties: GIS editors add annotation and styling keys, so "name", "title",
//     "description", "comment", "marker-color", "marker-size", "marker-symbol" and any key
//     starting with "x-" are accepted and ignored. Every other unknown key is an error, so that
//     typos in "kind" or "hold_s" are still caught.
// With no "vehicles" (either format) MissionParseOptions::default_vessel supplies one vehicle.
#pragma once

#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace waverley::protocol {

// Resolves a vessel reference (a preset name such as "waverley-asv" or a file path) to its JSON.
// Throws Error(kNotFound) when it cannot.
using VesselResolver = std::function<nlohmann::json(const std::string& ref)>;

// The resolver for built-in presets (examples/vessels compiled into the library) and, failing
// that, JSON files on disk relative to `base_dir` (absolute paths are used as they are). A
// preset name always wins over a file of the same name.
VesselResolver default_vessel_resolver(std::string base_dir = ".");
// The built-in preset names ("otter", "waverley-asv"), for help texts and error messages.
std::vector<std::string> vessel_preset_names();

Vessel parse_vessel(const nlohmann::json& j, const std::string& path = "");
nlohmann::json to_json(const Vessel& v);
// A thruster's power block {k_forward, k_reverse, exponent, dead_band_n}, as in the vessel file.
nlohmann::json to_json(const PowerCurve& p);

struct MissionParseOptions {
  VesselResolver resolve_vessel;  // empty: default_vessel_resolver(".")
  // Used when the document has no vehicles (GeoJSON without a `vehicles` member): one vehicle
  // "vehicle-1" with this vessel and `default_budget_j` (or the vessel battery minus 20 %).
  std::optional<Vessel> default_vessel;
  std::optional<double> default_budget_j;
};

// Accepts the native mission JSON and a GeoJSON FeatureCollection (told apart by the GeoJSON
// "type" member), as described at the top of this file.
Mission parse_mission(const nlohmann::json& j, const MissionParseOptions& options);

// An environment block on its own, as a mission's "environment" (a weather file); errors name
// their field below `path`.
Environment parse_environment(const nlohmann::json& j, const std::string& path = "");

// The native JSON of a mission, self-contained (vessels inline, with "vessel_ref" naming where
// they came from; positions as lat/lon) so that parse_mission(to_json(m)) reproduces m.
nlohmann::json to_json(const Mission& m);
// The same mission as a GeoJSON FeatureCollection (home first, then the tasks in order), e.g.
// for map display; parse_mission reads it back to the same mission.
nlohmann::json to_geojson(const Mission& m);

// Parses a JSON document (a request body, a file's text). Errors are kParseError: `source`
// (e.g. "request body", a quoted file name) starts the message, a syntax error gives its line
// and column, invalid UTF-8 is a syntax error, a key repeated within one object names its
// pointer in field(), and nesting deeper than `max_depth` is refused before it is built.
inline constexpr int kMaxJsonDepth = 64;
nlohmann::json parse_json_text(std::string_view text, const std::string& source,
                               int max_depth = kMaxJsonDepth);

// Reads a file and parses it as JSON (parse_json_text); errors (kNotFound, kParseError) name the
// file, and a parse error its line and column. A key repeated within one object is a kParseError
// whose field() is its pointer (JSON parsers silently keep one of the two values).
nlohmann::json read_json_file(const std::string& path);

// read_json_file + parse_mission; without a resolver in `options`, vessel files are looked up
// relative to the mission file's directory (not the working directory).
Mission read_mission_file(const std::string& path, MissionParseOptions options = {});

}  // namespace waverley::protocol
