// JSON <-> protocol types, with validation in one place. Every error is a waverley::Error whose
// field() is the JSON pointer that failed and whose message says what was expected, e.g.
// "/tasks/3/position/lat: expected a number in [-90, 90]".
#pragma once

#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace waverley::protocol {

// Resolves a vessel reference (a preset name such as "waverley-asv" or a file path) to its JSON.
// Throws Error(kNotFound) when it cannot.
using VesselResolver = std::function<nlohmann::json(const std::string& ref)>;

// The resolver for built-in presets (examples/vessels compiled into the library) and, failing
// that, JSON files on disk relative to `base_dir`.
VesselResolver default_vessel_resolver(std::string base_dir = ".");

Vessel parse_vessel(const nlohmann::json& j, const std::string& path = "");
nlohmann::json to_json(const Vessel& v);

struct MissionParseOptions {
  VesselResolver resolve_vessel;  // required when vehicles reference vessels by name
  // Used when the document has no vehicles (GeoJSON without a `vehicles` member): one vehicle
  // "vehicle-1" with this vessel and `default_budget_j` (or the vessel battery minus 20 %).
  std::optional<Vessel> default_vessel;
  std::optional<double> default_budget_j;
};

// Accepts the native mission JSON ({"version": 1, "home": ..., "tasks": [...], ...}) and a GeoJSON
// FeatureCollection (Point features; the home is the feature with "home": true; vehicles,
// environment and planner as foreign members).
Mission parse_mission(const nlohmann::json& j, const MissionParseOptions& options);
nlohmann::json to_json(const Mission& m);

// Reads a file and parses it as JSON; errors (kNotFound, kParseError) name the file.
nlohmann::json read_json_file(const std::string& path);

}  // namespace waverley::protocol
