// Planning a mission: plan_mission turns a mission into its plan (the document and its types are
// protocol/plan.hpp), optionally with the state that replans work on (replan.hpp).
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/plan.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace waverley::flight {
struct FlightCalibration;  // flight_model/flight_matrix.hpp
}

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
//
// `basis`: what a plan of a world near this one leaves to start from (a campaign's hindsight
// plans each run's true world on the forecast's plan).
struct PlanBasis {
  // Flight mode, per mission vehicle: the calibration to scale the legs by instead of flying
  // them again (flight_calibration() of the basis's state); null or absent: measured.
  std::vector<std::shared_ptr<const flight::FlightCalibration>> calibrations;
  // Per mission vehicle, a route (task ids) the solver's search starts from.
  std::vector<std::vector<std::string>> initial_routes;
  // The solver's stop after this many iterations without improvement; 0: its automatic one. A
  // search started from a near world's routes needs less than one from nothing.
  std::int64_t stagnation_iterations = 0;
};
PlannedMission plan_mission_with_state(const protocol::Mission& mission,
                                       const PlanProgress& progress = {},
                                       const PlanBasis& basis = {});

// Flight mode: the calibration the legs of mission.vehicles[vehicle]'s group were scaled by
// (null in the other modes, or when the group is not built).
std::shared_ptr<const flight::FlightCalibration> flight_calibration(const PlanState& state,
                                                                    std::size_t vehicle);

using protocol::to_json;  // the plan document's writers

}  // namespace waverley::planner
