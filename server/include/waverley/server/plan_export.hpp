// Plan exports for operator tools, pure conversions of a stored plan (planner::to_json) and its
// mission (positions looked up by task id, so they are exactly the mission's):
//  - GeoJSON (RFC 7946, [lon, lat]): the home point, every task point with the vehicle and
//    the 1-based visiting order (null when unassigned), one LineString per vehicle route from
//    its start (the plan's "start" after a replan, else the vehicle's start) to home;
//  - a QGroundControl .plan (fileType "Plan", version 1) for one vehicle: its tasks as
//    MAV_CMD_NAV_WAYPOINT items (hold time for hold tasks), ending with a waypoint at home.
// A plan's task entries may be ids or objects with an "id".
#pragma once

#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace waverley::server {

// MAVLink numbers used by the .plan export.
inline constexpr int kMavCmdNavWaypoint = 16;
inline constexpr int kMavFrameGlobalRelativeAlt = 3;
inline constexpr int kMavTypeSurfaceBoat = 11;
inline constexpr int kMavAutopilotArdupilot = 3;  // ArduPilot (Rover drives boats)
// Acceptance radius when the vessel gives none (control.arrival_radius_m).
inline constexpr double kDefaultAcceptanceRadiusM = 2.0;

// Throws Error(kInternal) when the plan names a task or vehicle the mission does not have.
nlohmann::ordered_json plan_geojson(const protocol::Mission& mission, const nlohmann::json& plan);

// Throws Error(kNotFound, field "vehicle") when the plan has no vehicle `vehicle`.
nlohmann::ordered_json qgc_plan(const protocol::Mission& mission, const nlohmann::json& plan,
                                const std::string& vehicle);

}  // namespace waverley::server
