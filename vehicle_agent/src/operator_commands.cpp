#include "waverley/agent/operator_commands.hpp"

#include <string>

namespace waverley::agent {

CommandDecision decide_command(const protocol::ReceivedCommand& received, Activity activity) {
  CommandDecision d;
  d.event = {{"command", received.name}, {"seq", received.seq}};
  if (!received.command) {
    d.event["ignored"] = "unknown command";
    return d;
  }
  const protocol::Command& c = *received.command;
  switch (c.kind) {
    case protocol::CommandKind::kPause:
    case protocol::CommandKind::kGoto:
      if (activity == Activity::kHoldingForReplan) {
        d.event["ignored"] = "holding for a replan";
        return d;
      }
      if (c.kind == protocol::CommandKind::kGoto) {
        d.event["x"] = c.target_local.east_m;
        d.event["y"] = c.target_local.north_m;
      }
      break;
    case protocol::CommandKind::kResume:
      if (activity != Activity::kPaused && activity != Activity::kGoto) {
        d.event["ignored"] = "not paused";
        return d;
      }
      break;
    case protocol::CommandKind::kReturnHome:
      break;
  }
  d.apply = c;
  return d;
}

}  // namespace waverley::agent
