// Runs an Agent tick by tick at its control rate: paced in real time (speed-up 1, the vehicle),
// faster by a factor (a simulation someone watches), or as fast as the CPU allows (speed-up 0,
// campaigns and tests). Stops when the agent is done, in emergency, past the time limit, or
// when asked to.
#pragma once

#include "waverley/agent/agent.hpp"

#include <atomic>
#include <functional>
#include <string>

namespace waverley::agent {

struct RunOptions {
  double speedup = 1.0;          // agent seconds per wall second; <= 0: no pacing
  double max_duration_s = 7200;  // agent time; the run stops (stranded) past it
  const std::atomic<bool>* stop_requested = nullptr;  // e.g. set by SIGINT/SIGTERM
  // Called after every tick with the agent and its time (an evaluation watching the flight).
  std::function<void(const Agent&, double t_s)> after_tick;
  bool IsValid(std::string* error) const;
};

// Returns the agent time at which the run ended.
double run_agent(Agent& agent, const RunOptions& options);

}  // namespace waverley::agent
