// Shoreside replan (SPEC §3 "Shoreside replan"): a vehicle reports what it completed and
// skipped, where it is and the energy it has used; its new route keeps the tasks neither done
// nor given up (nor routed to another vehicle), starts at the reported location L, fits in the
// energy left, and is found in a small fraction of the initial planning time because only the
// legs from L are simulated: the rest of the scenario matrix is kept from planning.
#pragma once

#include "waverley/energy_model/leg_row.hpp"
#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/flight_model/flight_matrix.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/replan.hpp"
#include "waverley/solver/problem.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace waverley::planner {

using protocol::VehicleBelief;

// One solve of the initial planning: vehicles that share a vessel and speed, on one matrix of
// home (node 0), the group's tasks (1 .. first_start - 1) and the starts away from home.
// Immutable once built; not movable (the solver problem views the matrix's samples).
struct GroupState {
  std::vector<std::size_t> vehicles;  // indices into mission.vehicles, in solver order
  std::vector<energy::MatrixNode> nodes;
  std::vector<int> task_of_node;  // index into mission.tasks, -1 for home and starts
  std::vector<int> start_node;    // per vehicle of the group
  int first_start = 0;
  // The legs' model. In flight mode `trajectory` is the paper-mode base the matrix is scaled
  // from (flight_model/flight_matrix.hpp), and `calibration` what it was scaled by: measured for
  // the lead vessel, or a basis's (PlanBasis).
  protocol::TrajectoryMode mode = protocol::TrajectoryMode::kFlight;
  energy::TrajectoryOptions trajectory;
  std::shared_ptr<const flight::FlightCalibration> calibration;
  energy::ScenarioMatrixOptions matrix_options;
  energy::ScenarioMatrix matrix;
  solver::Problem problem;  // leg means as costs, the matrix's scenarios as risk samples
  std::unique_ptr<energy::LegRowBuilder> rows;  // legs from a replan location

  GroupState() = default;
  GroupState(const GroupState&) = delete;
  GroupState& operator=(const GroupState&) = delete;
  int node_of_task(const std::string& id) const;  // -1 when the task is not in the group
  std::size_t bytes() const;                      // memory held (matrix and problem)
};

// The planning state of a mission: how its vehicles were grouped, and per group the matrix and
// problem. Groups may be absent (null) until needed: ensure_group() builds them.
//
// Deterministic from the mission alone: a group's matrix depends only on its nodes, the vessel,
// the environment and the seed. For "top" and "ordered" missions the one group has every task,
// as in planning. For "sequential" missions (mixed vessels) planning gives each later group the
// tasks earlier groups left, which depends on the solves; a rebuilt group has every task
// instead (a superset: the shared legs are identical, and replans only consider tasks that no
// other vehicle holds).
struct PlanState {
  std::string method;                 // top | ordered | sequential
  std::vector<int> group_of_vehicle;  // mission vehicle index -> group
  std::vector<std::vector<std::size_t>> group_vehicles;
  std::vector<std::shared_ptr<const GroupState>> groups;
  std::size_t bytes() const;  // memory held by the groups built so far
};

// The layout (groups, no matrices yet) that plan_mission uses for this mission.
std::shared_ptr<PlanState> plan_state_layout(const protocol::Mission& mission);
// Every group built (what plan_mission would keep), without solving.
std::shared_ptr<PlanState> build_plan_state(const protocol::Mission& mission,
                                            const PlanProgress& progress = {});
// The group of mission.vehicles[vehicle], built first if absent (throws kNotFound for an
// unknown vehicle). Not thread-safe on one state: callers serialise replans of a mission.
const GroupState& ensure_group(const protocol::Mission& mission, PlanState& state,
                               std::size_t vehicle, const PlanProgress& progress = {});

struct ReplanRequest {
  std::string vehicle;
  // The vehicle's current route (task ids in order, from the latest stored plan). Its
  // remaining part warm-starts the search.
  std::vector<std::string> route;
  // Cumulative since the mission start. Ids must be mission tasks.
  std::vector<std::string> completed, skipped;
  // Tasks that stay out of this vehicle's route: on other vehicles' routes, or done by them.
  std::vector<std::string> unavailable;
  // Where the vehicle is: WGS-84, or local metres about home when `location_geo` is empty.
  std::optional<protocol::LatLon> location_geo;
  protocol::LocalPoint location_local;
  double energy_consumed_j = 0.0;  // E(k), since the mission start
  double replan_basis_j = 0.0;     // VehiclePlan::replan_basis_j of the current plan
  // What the vehicle learned (its scale on the worlds' energies, their weights, its usable
  // energy left): the new route's flights are priced and checked with it. Empty: the plan's.
  std::optional<VehicleBelief> belief;
  // The vehicle asks for more (it has energy to spare): unless the new route carries more reward
  // than what is left of `route`, that route is kept (flown again for its numbers).
  bool only_if_more_reward = false;
};

struct ReplanOptions {
  // Solver wall-clock limit; <= 0: automatic, 0.1 x the mission's time_limit_s capped at
  // max_time_limit_s (the search is warm-started and usually stops on stagnation before).
  double time_limit_s = 0.0;
  double max_time_limit_s = 0.2;
  int solver_threads = 1;  // replans run on request threads
  // A location this close to home, the vehicle's start or a task it completed or skipped is
  // taken as that node (its matrix row is used, nothing is simulated).
  double at_node_radius_m = 0.5;
  bool IsValid(std::string* error) const;
};

struct ReplanOutcome {
  VehiclePlan plan;  // legs from "location" (or the node it is at), budget_j = budget below
  // The solver's status; infeasible when the energy left cannot even bring the vehicle home: the
  // plan is then the leg straight home (a vehicle must always be told where to go).
  protocol::SolveStatus status = protocol::SolveStatus::kFeasible;
  bool return_home = false;
  double budget_j = 0.0;  // replan_basis_j - energy_consumed_j, at least 0
  std::string at_node;    // id of the node the location was taken as, or empty
  int row_samples = 0;    // draws behind the legs from L (0 when at a node)
  double row_s = 0.0;     // simulating the legs from L
  double solve_s = 0.0;
  double total_s = 0.0;
  double time_limit_s = 0.0;  // what the solver was given
  bool kept_route = false;    // only_if_more_reward and nothing better: the route asked about
};

// Throws waverley::Error (kInvalidField / kNotFound) on ids that are not mission tasks or an
// unknown vehicle, std::invalid_argument for invalid options.
ReplanOutcome replan_vehicle(const protocol::Mission& mission, PlanState& state,
                             const ReplanRequest& request, const ReplanOptions& options = {});

// The replan rule, one for the server and the in-process link: a vehicle's report against the
// plan in force (version `latest_version`), the vehicle's new route, and how it goes into the
// plan. prepare_replan checks and solves without changing the plan; apply_replan writes the
// result as the new version.
struct PreparedReplan {
  std::size_t vehicle = 0;  // index into plan.vehicles
  ReplanRequest request;    // as given to replan_vehicle
  ReplanOutcome outcome;
  VehiclePlan part;  // the vehicle's new part: outcome.plan with what the vehicle reported
};

// Throws waverley::Error: kNotFound for a vehicle the plan does not have; kConflict (field
// /plan_version) when the report names a version before the vehicle's route last changed or
// after `latest_version`; the errors of replan_vehicle.
PreparedReplan prepare_replan(const protocol::Mission& mission, PlanState& state,
                              const protocol::Plan& plan, int latest_version,
                              const std::string& vehicle, const protocol::ReplanRequest& report,
                              const ReplanOptions& options = {});

// The vehicle's part replaced (its route_version = `version`), the plan's reward and unassigned
// tasks brought up to date.
void apply_replan(const protocol::Mission& mission, protocol::Plan& plan,
                  const PreparedReplan& replan, int version);

// The answer's "replan" object.
protocol::ReplanSummary replan_summary(const PreparedReplan& replan, const std::string& request_id,
                                       double total_s);

}  // namespace waverley::planner
