#include "waverley/protocol/events.hpp"

#include <array>
#include <utility>

namespace waverley::protocol {
namespace {

constexpr std::array<std::pair<EventKind, std::string_view>, 16> kEventNames{{
    {EventKind::kPlanStarted, "plan_started"},
    {EventKind::kTaskDone, "task_done"},
    {EventKind::kTaskSkipped, "task_skipped"},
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
}};

}  // namespace

std::string_view event_name(EventKind kind) {
  for (const auto& [k, name] : kEventNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<EventKind> parse_event_kind(std::string_view name) {
  for (const auto& [k, n] : kEventNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

nlohmann::json event_json(EventKind kind, nlohmann::json fields) {
  nlohmann::json event = fields.is_object() ? std::move(fields) : nlohmann::json::object();
  event["kind"] = std::string(event_name(kind));
  return event;
}

}  // namespace waverley::protocol
