// Operator commands as the agent takes them (SPEC §3: they take precedence over the plan): what
// a received command does in the vehicle's current activity, and the fields of the "command"
// event that reports it. A pure decision; the agent carries it out.
//  - pause, goto: hold here / go to the waypoint (then hold), except while holding for a replan
//    (ignored: the shore's answer comes first);
//  - resume: back to the plan from paused or a go-to (ignored otherwise);
//  - return_home: at once, whatever the vehicle does (a replan out is no longer awaited);
//  - a command this vehicle does not know: ignored.
#pragma once

#include "waverley/agent/activity.hpp"
#include "waverley/protocol/command.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace waverley::agent {

struct CommandDecision {
  // Empty: ignored (the event says why).
  std::optional<protocol::Command> apply;
  nlohmann::json event = nlohmann::json::object();  // fields: command, seq, [ignored], [x, y]
};

CommandDecision decide_command(const protocol::ReceivedCommand& command, Activity activity);

}  // namespace waverley::agent
