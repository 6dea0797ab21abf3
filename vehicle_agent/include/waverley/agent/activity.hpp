// What the vehicle is doing, as one state machine: the supervisor owns the mode (following the
// plan, holding for a replan, returning home, emergency, done) and the agent adds only what the
// supervisor does not know, its phase (starting, on a leg, holding at a task, paused or going to
// an operator's waypoint). The activity is derived from the two, never stored, so the agent's
// activity and the supervisor's mode cannot disagree: e.g. a leg flown while the supervisor
// returns home is the leg home.
#pragma once

#include "waverley/agent/supervisor.hpp"

namespace waverley::agent {

// The activity's wire name is telemetry "mode" and timeseries.csv "mode".
enum class Activity {
  kStarting,          // navigation not initialised yet (no GPS fix or heading)
  kTransit,           // LOS to the current task, following the plan
  kHoldingTask,       // station keeping at a hold task
  kHoldingForReplan,  // DP while the replan is out
  kReturningHome,
  kPaused,  // operator: hold here
  kGoto,    // operator: go to a waypoint, then hold there
  kDone,    // home: motors off
  kEmergency,
};
const char* to_string(Activity activity);

// The agent's part of the state.
enum class Phase {
  kStarting,    // waiting for navigation
  kOnLeg,       // flying the supervisor's current leg (a task, or home)
  kAtHoldTask,  // station keeping at a hold task until its time is over
  kPaused,      // operator: holding where the pause found it (or where a go-to ended)
  kGoto,        // operator: on the way to a waypoint
};

// The supervisor's mode wins where it says more than the phase: emergency, done and holding for a
// replan whatever the phase; paused and go-to are the operator's, in any other mode.
Activity activity_of(SupervisorMode mode, Phase phase);

// LOS transit with the autopilot.
bool is_moving(Activity activity);
// Station keeping with DP (the controllers run).
bool is_station_keeping(Activity activity);

}  // namespace waverley::agent
