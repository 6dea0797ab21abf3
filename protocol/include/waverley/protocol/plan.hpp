// The plan document: which tasks each vehicle visits, in which order, what every leg is expected
// to cost, and the risk that the route's energy exceeds the vehicle's budget, both under the
// Gaussian sum of independent legs and from the common-random-number scenarios. The planner
// writes it, the server stores and edits it (replans), the vehicle reads its part.
//
// JSON: {"mission", "status", "method", "reward", "reward_available", "vehicles": [vehicle...],
// "unassigned", "matrix": {samples, scenarios, normality_rejected_fraction}, "timings"}; per
// vehicle: id, budget_j, tasks (ids, visiting order), ordered_tasks (objects: id, lat, lon, x_m,
// y_m, reward, kind, hold_s), reward, energy_mean_j / energy_std_j (mu_Hp, sigma_Hp), the risk
// figures p_exceed_gaussian, p_exceed_scenarios and p_run_out (null when not computed), legs,
// start and home ({lat, lon, x_m, y_m}), battery {capacity_j, capacity_std_j, limit_voltage_v,
// state_of_charge, usable_j, usable_std_j}, thresholds {checks, delta_b, delta_p, delta_t,
// delta_r}, replan_basis_j, cruise_speed_mps, energy {evaluation, route_scenarios, repairs,
// quantiles}, worlds (flight mode, RouteWorlds); after a replan also completed, skipped,
// task_energies_j, route_version, return_home, replan_status.
// One vehicle's plan as served to it: {"mission", "plan_version", "status", "method", "vehicle"}.
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace waverley::protocol {

// How a plan's routes were found, as the solver reports it.
enum class SolveStatus {
  kOptimal,     // proven best
  kFeasible,    // within every budget, not proven best (or a mix of groups)
  kTimeLimit,   // the search stopped at its time limit
  kInfeasible,  // nothing fits (a replan then sends the vehicle home)
};
inline constexpr core::EnumName<SolveStatus> kSolveStatusNames[] = {
    {SolveStatus::kOptimal, "optimal"},
    {SolveStatus::kFeasible, "feasible"},
    {SolveStatus::kTimeLimit, "time_limit"},
    {SolveStatus::kInfeasible, "infeasible"}};
constexpr const auto& enum_names(SolveStatus) { return kSolveStatusNames; }

struct PlannedLeg {
  std::string from, to;
  double mean_j = 0.0, std_j = 0.0;
  // Flight mode, where the route was flown in every scenario: the leg's 5 %, 50 % and 95 %
  // quantiles, and its energy per scenario (in memory only, not in the JSON document). NaN and
  // empty otherwise.
  double p05_j = std::numeric_limits<double>::quiet_NaN();
  double p50_j = std::numeric_limits<double>::quiet_NaN();
  double p95_j = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> scenarios_j;

  static PlannedLeg of(std::string from, std::string to, double mean_j, double std_j) {
    PlannedLeg leg;
    leg.from = std::move(from);
    leg.to = std::move(to);
    leg.mean_j = mean_j;
    leg.std_j = std_j;
    return leg;
  }
};

// A task on a route, with what the vehicle needs to fly it.
struct PlannedTask {
  std::string id;
  protocol::Position position;
  double reward = 0.0;
  protocol::TaskKind kind = protocol::TaskKind::kWaypoint;
  double hold_s = 0.0;
};

// What the onboard supervisor (SPEC §3) needs besides the route: H_b, the battery's charge at
// launch and its usable energy, the checks and their thresholds.
struct SupervisorSettings {
  double battery_capacity_j = 0.0;      // mu_eb: the energy in the battery at launch
  double battery_capacity_std_j = 0.0;  // sigma_eb
  double limit_voltage_v = 0.0;         // V_lim
  double state_of_charge = 1.0;         // at launch
  // The battery's usable energy where the route starts (at launch; a replan's at its location):
  // down to its cut-off at the hotel load (energy_model/battery_model.hpp), and its spread; NaN
  // when not computed (not in flight mode, an older document).
  double usable_j = std::numeric_limits<double>::quiet_NaN();
  double usable_std_j = std::numeric_limits<double>::quiet_NaN();
  SupervisorChecks checks = SupervisorChecks::kBelief;
  double delta_b = 0.0, delta_p = 0.0, delta_t = 0.0;
  double delta_r = -1.0;
};

// The route's Monte Carlo worlds, as the onboard belief needs them (flight mode): the worlds
// whose flights completed, by index (the matrix's draw: world i is the same vessel and weather
// in every plan and replan of the mission), and for each leg its energy and duration there and
// the energy of going straight home from the leg's start there, with each world's mean wind
// (where the air moves to: what the vehicle's anemometer would read, gusts averaged out).
// On the wire: "worlds": {"index", "wind_east_mps", "wind_north_mps", "legs": [{"energy_j",
// "duration_s", "home_j"}, ...]} (one per leg, in the legs' order, each array one per world).
struct RouteWorlds {
  std::vector<int> index;
  std::vector<double> wind_east_mps, wind_north_mps;
  std::vector<std::vector<double>> leg_j, leg_s, home_j;  // [leg][world]
  bool empty() const { return index.empty(); }
  std::size_t size() const { return index.size(); }
};

struct VehiclePlan {
  std::string vehicle;
  // The budget the route was planned against: the vehicle's budget, or after a replan the
  // energy left (replan_basis_j - energy consumed).
  double budget_j = 0.0;
  std::vector<std::string> tasks;  // in visiting order, without home
  std::vector<PlannedTask> stops;  // the same tasks with positions, rewards, kinds
  std::vector<PlannedLeg> legs;    // start -> ... -> home
  protocol::Position start;        // where the route begins (the start, or a replan location)
  protocol::Position home;
  SupervisorSettings supervisor;
  // What a replan request's energy_consumed_j (energy used since the mission start) is measured
  // against, kept by every replan: the vehicle's budget (belief checks), or energy_mean_j of its
  // initial route (paper checks, the paper's mu_Hp).
  double replan_basis_j = 0.0;
  double reward = 0.0;
  double energy_mean_j = 0.0;
  // Flight mode: the std of the route's energy across the scenarios it was flown in (the legs'
  // correlation included). Other modes: sqrt of the sum of leg variances.
  double energy_std_j = 0.0;
  double p_exceed_gaussian = 0.0;
  double p_exceed_scenarios = 0.0;
  // Flight mode: how the numbers above were made. "route_flights": the route flown in
  // `route_scenarios` worlds; else "matrix" (sums of matrix legs).
  std::string evaluation = "matrix";
  int route_scenarios = 0;
  double energy_p05_j = std::numeric_limits<double>::quiet_NaN();
  double energy_p50_j = std::numeric_limits<double>::quiet_NaN();
  double energy_p95_j = std::numeric_limits<double>::quiet_NaN();
  double duration_mean_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> route_scenarios_j;  // per scenario (+infinity: the flight did not finish)
  // Flight mode: P(route energy > the battery's usable energy), from the flights; NaN otherwise.
  double p_run_out = std::numeric_limits<double>::quiet_NaN();
  RouteWorlds worlds;  // flight mode; empty otherwise
  int repairs = 0;     // tasks dropped because the flown route broke the budget or the risk bound
  double cruise_speed_mps = 0.0;  // the vehicle's speed set-point the plan was flown at

  // Set by a replan (planner/replan.hpp apply_replan) and written only then: what the vehicle
  // reported done and given up (cumulative), the energies it measured on its completed tasks,
  // the plan version its route last changed in, and the replan's outcome.
  bool replanned = false;
  std::vector<std::string> completed, skipped;
  std::map<std::string, double> task_energies_j;
  int route_version = 0;
  bool return_home = false;  // no task was affordable: the route is the leg home
  SolveStatus replan_status = SolveStatus::kFeasible;
};

struct PlanTimings {
  double matrix_s = 0.0;
  double solve_s = 0.0;
  double routes_s = 0.0;  // flight mode: flying the planned routes in every scenario, repairs
};

struct Plan {
  std::string mission;
  SolveStatus status = SolveStatus::kFeasible;
  // How the routes were found: "top" (team orienteering on one shared matrix), "ordered" (the
  // mission's task order kept, tasks dropped to fit) or "sequential" (vehicles with different
  // vessels, each planned on its own matrix in turn).
  std::string method;
  std::vector<VehiclePlan> vehicles;
  std::vector<std::string> unassigned;
  double reward = 0.0;
  double reward_available = 0.0;
  int samples = 0, scenarios = 0;
  double normality_rejected_fraction = 0.0;
  PlanTimings timings;
};

nlohmann::json to_json(const Position& position);  // {lat, lon, x_m, y_m}
nlohmann::json to_json(const VehiclePlan& vehicle);
nlohmann::json to_json(const Plan& plan);

// The inverse of to_json (leg scenarios and route_scenarios_j are not in the document). Throws
// waverley::Error (kInvalidField, kMissingField) naming the field. Keys it does not know are
// left alone, so that a document may grow without breaking its readers.
VehiclePlan parse_vehicle_plan(const nlohmann::json& vehicle, const std::string& path = "");
Plan parse_plan(const nlohmann::json& plan);

// One vehicle's plan as the server serves it (GET .../vehicles/{vehicle}/plan, the replan answer).
nlohmann::json vehicle_plan_document(const std::string& mission, int plan_version, const Plan& plan,
                                     const VehiclePlan& vehicle);

}  // namespace waverley::protocol
