// Vehicle events on the wire: what the onboard agent reports in its telemetry samples'
// "events" (and logs), each {"kind": <name>, ...fields of that kind}. The kinds are this enum;
// the server stores and forwards any kind (an older server must not reject a newer vehicle).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string_view>

namespace waverley::protocol {

enum class EventKind {
  kPlanStarted,       // navigation ready, the first plan begins: plan_version, tasks
  kTaskDone,          // task, reward, energy_j (measured), predicted_j
  kTaskSkipped,       // task, s_t, energy_budget_j, reward_counted (Alg. 1)
  kHoldStarted,       // a station-keeping task: task, hold_s
  kReplanRequested,   // s_p, from_shore_m
  kReplanRetry,       // request_id
  kReplanUnanswered,  // status, error, retry_in_s
  kReplanFailed,      // reason (and http_status, error when refused)
  kReplanReceived,    // plan_version, tasks, energy_mean_j, return_home, held_s
  kReturnHome,        // reason (battery: s_b)
  kCommand,           // an operator command: command, seq (ignored: why, when not applied)
  kGotoReached,       // x, y
  kResumed,           // reason
  kEmergency,         // voltage_v: emergency power save, motors off
  kHome,              // energy_used_j: the mission is over
  kStopped,           // reason: the run ended before home (time limit, shutdown)
};

// The wire name ("plan_started", ...).
std::string_view event_name(EventKind kind);
std::optional<EventKind> parse_event_kind(std::string_view name);

// {"kind": event_name(kind), ...fields}; `fields` must be an object (or null) without "kind".
nlohmann::json event_json(EventKind kind, nlohmann::json fields = nlohmann::json::object());

}  // namespace waverley::protocol
