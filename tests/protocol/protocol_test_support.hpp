// Shared helpers for the protocol tests: source paths, error expectations, small documents.
#pragma once

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <string>

namespace waverley::protocol::test {

using nlohmann::json;

inline std::string source_path(const std::string& relative) {
  return std::string(WAVERLEY_SOURCE_DIR) + "/" + relative;
}

// The trial datum ("Waverley Lake basecamp").
inline constexpr double kDatumLat = -41.431043;
inline constexpr double kDatumLon = 147.188485;

// Passes when `f` throws a waverley::Error with this code and field (JSON pointer) whose bare
// message contains `contains`; the failure text shows what was thrown instead.
template <typename F>
::testing::AssertionResult fails_with(F&& f, ErrorCode code, const std::string& field,
                                      const std::string& contains = "") {
  try {
    f();
  } catch (const Error& e) {
    if (e.code() == code && e.field() == field && e.message().find(contains) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "expected " << error_code_name(code) << " at \"" << field << "\" containing \""
           << contains << "\", got " << error_code_name(e.code()) << ": " << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "expected waverley::Error, got: " << e.what();
  }
  return ::testing::AssertionFailure() << "expected an error, none was thrown";
}

// A small valid native mission: one task by lat/lon, one hold task by local metres.
inline json native_mission() {
  return json::parse(R"({
    "version": 1,
    "name": "unit",
    "home": {"lat": -41.431043, "lon": 147.188485},
    "vehicles": [{"id": "asv-1", "vessel": "waverley-asv", "budget_j": 100000}],
    "tasks": [
      {"id": "a", "position": {"lat": -41.4308, "lon": 147.1887}, "reward": 3},
      {"id": "b", "position": {"east_m": 10.0, "north_m": -5.0}, "reward": 5, "kind": "hold",
       "hold_s": 30}
    ],
    "environment": {"wind": {"speed_mps": 3, "from_deg": 270, "gust_mps": 1},
                    "current": {"speed_mps": 0.1, "to_deg": 90}},
    "planner": {"mode": "realistic", "samples": 2000, "scenarios": 500, "seed": 42,
                "risk": {"mode": "scenarios", "alpha": 0.1}, "delta_t": 0.5}
  })");
}

// A small valid GeoJSON mission: home first, then two waypoints and a hold.
inline json geojson_mission() {
  return json::parse(R"({
    "type": "FeatureCollection",
    "name": "unit-geojson",
    "vehicles": [{"id": "asv-1", "vessel": "waverley-asv", "budget_j": 50000}],
    "environment": {"wind": {"speed_mps": 2, "from_deg": 180}},
    "features": [
      {"type": "Feature", "geometry": {"type": "Point", "coordinates": [147.188485, -41.431043]},
       "properties": {"home": true}},
      {"type": "Feature", "geometry": {"type": "Point", "coordinates": [147.1887, -41.4308]},
       "properties": {"id": "a", "reward": 3}},
      {"type": "Feature", "geometry": {"type": "Point", "coordinates": [147.1881, -41.4312]},
       "properties": {"id": "b", "reward": 4, "kind": "waypoint"}},
      {"type": "Feature", "geometry": {"type": "Point", "coordinates": [147.1889, -41.4313]},
       "properties": {"id": "c", "reward": 6, "kind": "hold", "hold_s": 45}}
    ]
  })");
}

inline Mission parse(const json& j) { return parse_mission(j, MissionParseOptions{}); }

// A fresh, empty directory for one test (removed by the caller's fixture or left in /tmp).
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("waverley-protocol-" + std::string(info->test_suite_name()) + "-" +
                    info->name() + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A table-driven bad-input case: a JSON patch that breaks one thing in a valid document, and the
// error that must come back naming the field.
struct BadCase {
  const char* name;
  const char* patch;  // RFC 6902 JSON patch applied to the valid document
  ErrorCode code;
  const char* field;
  const char* contains;
};
// gtest prints the case name instead of the struct's bytes.
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

}  // namespace waverley::protocol::test
