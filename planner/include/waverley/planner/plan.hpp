// Planning a mission: plan_mission turns a mission into its plan (the document and its types are
// protocol/plan.hpp), optionally with the state that replans work on (replan.hpp).
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/plan.hpp"

#include <memory>

namespace waverley::planner {

using protocol::Plan;
using protocol::PlannedLeg;
using protocol::PlannedTask;
using protocol::PlanTimings;
using protocol::SupervisorSettings;
using protocol::VehiclePlan;

using PlanProgress = energy::ProgressCallback;

struct PlanState;  // replan.hpp: the matrices and problems behind a plan, kept for replans

// Throws waverley::Error for missions that cannot be planned (no vehicles, invalid options).
Plan plan_mission(const protocol::Mission& mission, const PlanProgress& progress = {});

// The same, also handing back the planning state (matrix, solver problem, node mapping per
// group of vehicles) that replan_vehicle() works on. The state is a function of the mission
// alone (see build_plan_state), so a restarted process can rebuild it instead of keeping it.
struct PlannedMission {
  Plan plan;
  std::shared_ptr<PlanState> state;
};
PlannedMission plan_mission_with_state(const protocol::Mission& mission,
                                       const PlanProgress& progress = {});

using protocol::to_json;  // the plan document's writers

}  // namespace waverley::planner
