// Operator commands to one vehicle (pause, resume, go to a position, return home), which take
// precedence over the vehicle's plan.
//
// POST body (no other keys):
//   "command"      "pause" | "resume" | "goto" | "return_home"
//   "lat", "lon"   goto only: the target in WGS-84 degrees, or
//   "x", "y"       goto only: the target in local metres east / north of the mission home;
//                  exactly one of the two pairs, within kMaxReplanDistanceKm of home
//   "hold_s"       goto only, optional: seconds to hold station at the target, [0, 86400]
// The stored command has both pairs filled in (the vehicle navigates in local metres, the
// operator page draws in lat/lon), so neither side converts; the server adds "seq" (1, 2, ...
// per vehicle) and "created_at".
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/protocol/geo.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace waverley::protocol {

inline constexpr double kMaxHoldSeconds = 86400.0;

enum class CommandKind { kPause, kResume, kGoto, kReturnHome };
inline constexpr core::EnumName<CommandKind> kCommandKindNames[] = {
    {CommandKind::kPause, "pause"},
    {CommandKind::kResume, "resume"},
    {CommandKind::kGoto, "goto"},
    {CommandKind::kReturnHome, "return_home"}};
constexpr const auto& enum_names(CommandKind) { return kCommandKindNames; }

struct Command {
  CommandKind kind = CommandKind::kPause;
  // goto only:
  LatLon target_geo;
  LocalPoint target_local;
  double hold_s = 0.0;
};

// The validated command as stored (both target pairs); throws waverley::Error naming the field
// (kParseError, kInvalidField, kMissingField: 400).
nlohmann::json parse_command(const nlohmann::json& body, const LatLon& home);

// A command as the vehicle receives it (stored form, with "seq"): the vehicle's reading, lenient
// so that a newer server's command is reported as unknown rather than failing the vehicle.
struct ReceivedCommand {
  std::int64_t seq = 0;
  std::string name;                // as sent
  std::optional<Command> command;  // empty: not a command this vehicle knows
};
ReceivedCommand read_command(const nlohmann::json& stored);

}  // namespace waverley::protocol
