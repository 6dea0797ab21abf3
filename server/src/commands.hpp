// Operator commands to one vehicle (pause, resume, go to a position, return home), which take
// precedence over the vehicle's plan. Private to server/src.
//
// POST body (no other keys):
//   "command"      "pause" | "resume" | "goto" | "return_home"
//   "lat", "lon"   goto only: the target in WGS-84 degrees, or
//   "x", "y"       goto only: the target in local metres east / north of the mission home;
//                  exactly one of the two pairs, within kMaxCommandRangeKm of home
//   "hold_s"       goto only, optional: seconds to hold station at the target, [0, 86400]
// The stored command has both pairs filled in (the vehicle navigates in local metres, the
// operator page draws in lat/lon), so neither side converts.
#pragma once

#include "waverley/protocol/geo.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>

namespace waverley::server {

// The same bound as a replan's location: a goto beyond it is a typo, not a waypoint.
inline constexpr double kMaxCommandRangeKm = 50.0;
inline constexpr double kMaxHoldSeconds = 86400.0;
// Commands per GET page (the vehicle pages on with ?after= the last seq).
inline constexpr std::size_t kCommandPage = 100;

// The validated command as stored; throws waverley::Error naming the field (kParseError,
// kInvalidField, kMissingField: 400).
nlohmann::json parse_command(const nlohmann::json& body, const protocol::LatLon& home);

}  // namespace waverley::server
