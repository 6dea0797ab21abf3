#include "waverley/agent/activity.hpp"

#include "waverley/core/enum_names.hpp"

namespace waverley::agent {
namespace {

constexpr core::EnumName<Activity> kActivityNames[] = {
    {Activity::kStarting, "starting"},
    {Activity::kTransit, "transit"},
    {Activity::kHoldingTask, "holding_task"},
    {Activity::kHoldingForReplan, "holding_for_replan"},
    {Activity::kReturningHome, "returning_home"},
    {Activity::kPaused, "paused"},
    {Activity::kGoto, "goto"},
    {Activity::kDone, "done"},
    {Activity::kEmergency, "emergency"},
};

}  // namespace

constexpr const auto& enum_names(Activity) { return kActivityNames; }
const char* to_string(Activity activity) { return core::name_of(activity).data(); }

Activity activity_of(SupervisorMode mode, Phase phase) {
  if (mode == SupervisorMode::kEmergency) return Activity::kEmergency;
  if (mode == SupervisorMode::kDone) return Activity::kDone;
  if (mode == SupervisorMode::kHoldingForReplan) return Activity::kHoldingForReplan;
  if (phase == Phase::kStarting) return Activity::kStarting;
  if (phase == Phase::kPaused) return Activity::kPaused;
  if (phase == Phase::kGoto) return Activity::kGoto;
  // Going home ends a task's hold too (the agent starts the leg home at once).
  if (mode == SupervisorMode::kReturningHome) return Activity::kReturningHome;
  return phase == Phase::kAtHoldTask ? Activity::kHoldingTask : Activity::kTransit;
}

bool is_moving(Activity a) {
  return a == Activity::kTransit || a == Activity::kReturningHome || a == Activity::kGoto;
}

bool is_station_keeping(Activity a) {
  return a == Activity::kHoldingTask || a == Activity::kHoldingForReplan || a == Activity::kPaused;
}

}  // namespace waverley::agent
