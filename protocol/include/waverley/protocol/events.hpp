// Vehicle events on the wire: what the onboard agent reports in its telemetry samples'
// "events" (and logs), each {"kind": <name>, ...fields of that kind}. The kinds are this enum;
// the server stores and forwards any kind (an older server must not reject a newer vehicle).
#pragma once

#include "waverley/core/enum_names.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string_view>

namespace waverley::protocol {

enum class EventKind {
  kPlanStarted,       // navigation ready, the first plan begins: plan_version, tasks
  kTaskDone,          // task, reward, energy_j (measured), predicted_j
  kTaskSkipped,       // task, s_t, energy_budget_j, reward_counted (Alg. 1)
  kRouteShortened,    // dropped (task ids), p_fit: out of the shore's range, what still fits
  kHoldStarted,       // a station-keeping task: task, hold_s
  kReplanRequested,   // s_p, from_shore_m
  kReplanRetry,       // request_id
  kReplanUnanswered,  // status, error, retry_in_s
  kReplanFailed,      // reason (and http_status, error when refused)
  kReplanReceived,    // plan_version, tasks, energy_mean_j, return_home, held_s
  kReturnHome,        // reason (battery: s_b; safe_return: p_home, home_j, usable_j; low_voltage:
                      // voltage_v, below_s; replan, operator, shore unreachable)
  kCommand,           // an operator command: command, seq (ignored: why, when not applied)
  kGotoReached,       // x, y
  kResumed,           // reason
  kEmergency,         // voltage_v: emergency power save, motors off
  kHome,              // energy_used_j: the mission is over
  kStopped,           // reason: the run ended before home (time limit, shutdown)
};

// The wire names (core::name_of, core::parse).
inline constexpr core::EnumName<EventKind> kEventKindNames[] = {
    {EventKind::kPlanStarted, "plan_started"},
    {EventKind::kTaskDone, "task_done"},
    {EventKind::kTaskSkipped, "task_skipped"},
    {EventKind::kRouteShortened, "route_shortened"},
    {EventKind::kHoldStarted, "hold_started"},
    {EventKind::kReplanRequested, "replan_requested"},
    {EventKind::kReplanRetry, "replan_retry"},
    {EventKind::kReplanUnanswered, "replan_unanswered"},
    {EventKind::kReplanFailed, "replan_failed"},
    {EventKind::kReplanReceived, "replan_received"},
    {EventKind::kReturnHome, "return_home"},
    {EventKind::kCommand, "command"},
    {EventKind::kGotoReached, "goto_reached"},
    {EventKind::kResumed, "resumed"},
    {EventKind::kEmergency, "emergency"},
    {EventKind::kHome, "home"},
    {EventKind::kStopped, "stopped"},
};
constexpr const auto& enum_names(EventKind) { return kEventKindNames; }
inline std::string_view event_name(EventKind kind) { return core::name_of(kind); }

// {"kind": event_name(kind), ...fields}; `fields` must be an object (or null) without "kind".
nlohmann::json event_json(EventKind kind, nlohmann::json fields = nlohmann::json::object());

}  // namespace waverley::protocol
