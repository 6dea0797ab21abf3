// The replan exchange on the wire (SPEC §3 "Replan request"; POST
// /v1/missions/{id}/vehicles/{vehicle}/replan): what a vehicle asks and what the server answers.
//
// Request: {"request_id": 1-128 characters, "plan_version": the plan the vehicle flies (>= 1),
// "completed": [task id], "skipped": [task id] (cumulative since the mission start, each task at
// most once over both), "task_energies": {task id: E_t measured, J} (optional), "location":
// {"x", "y"} local metres or {"lat", "lon"} WGS-84, within kMaxReplanDistanceKm of home,
// "energy_consumed_j": E(k) since the mission start, "belief": VehicleBelief (optional),
// "reason": why the vehicle asks (optional; ReplanReason's names)}. No other keys.
//
// Answer: the vehicle's plan document (plan.hpp vehicle_plan_document, its part marked as
// replanned) and "replan": ReplanSummary.
#pragma once

#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/plan.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::protocol {

// A location or goto target farther than this from home is a typo, not a position.
inline constexpr double kMaxReplanDistanceKm = 50.0;

// What the vehicle learned on the way (its belief checks, vehicle_agent/README.md), for the
// replan to price the remaining legs with, so that the new plan does not repeat the first one's
// optimism: {"energy_scale": what its legs cost over what the plan's worlds said (> 0),
// "energy_scale_std" (>= 0), "worlds": {"index": [world], "weight": [>= 0], "scale": [> 0],
// "scale_std": [>= 0]} (how likely it finds each of the plan's worlds, not all 0, and the scale
// it learned in each: a world whose legs were cheap needs more of it), "usable_j",
// "usable_std_j": its estimate of the usable energy left in its battery, "wind": {"east_mps",
// "north_mps": the mean wind its anemometer measured (where the air moves to), "gust_mps": the
// spread of its speed, "seconds": over how long}}; each key optional, "scale" and "scale_std"
// within "worlds" too (energy_scale's when absent). With a wind measured over at least
// kMinMeasuredWindS the replan flies its legs in that wind instead of the forecast's, and the
// scales and weights (learned against the forecast's worlds) are not applied.
struct WorldBelief {
  double weight = 1.0;
  double scale = 1.0, scale_std = 0.0;
};
struct MeasuredWind {
  double east_mps = 0.0, north_mps = 0.0;  // where the air moves to
  double gust_mps = 0.0;                   // the standard deviation of its speed
  double seconds = 0.0;                    // measured over
};
inline constexpr double kMinMeasuredWindS = 20.0;
struct VehicleBelief {
  double energy_scale = 1.0;
  double energy_scale_std = 0.0;
  std::map<int, WorldBelief> worlds;  // by world index; empty: all alike, energy_scale's
  std::optional<double> usable_j, usable_std_j;
  std::optional<MeasuredWind> wind;
};

// Why a vehicle asks (its belief checks; vehicle_agent/README.md): usable (its route may not fit
// the usable energy left), budget (the route's expected energy is beyond the budget), spare (it
// has energy to spare: a route that carries no more reward than its own is not wanted), none (not
// said: the paper's plan survival, or an older vehicle).
enum class ReplanReason { kNone, kUsable, kBudget, kSpare };
inline constexpr core::EnumName<ReplanReason> kReplanReasonNames[] = {
    {ReplanReason::kNone, "none"},
    {ReplanReason::kUsable, "usable"},
    {ReplanReason::kBudget, "budget"},
    {ReplanReason::kSpare, "spare"}};
constexpr const auto& enum_names(ReplanReason) { return kReplanReasonNames; }

struct ReplanRequest {
  std::string request_id;  // a retry repeats it: the server answers it once
  int plan_version = 0;
  std::vector<std::string> completed, skipped;
  std::map<std::string, double> task_energies_j;  // "task_energies" on the wire
  // Where the vehicle is: WGS-84 when given, else local metres about home.
  std::optional<LatLon> location_geo;
  LocalPoint location_local;
  double energy_consumed_j = 0.0;
  std::optional<VehicleBelief> belief;
  ReplanReason reason = ReplanReason::kNone;
};

nlohmann::json to_json(const ReplanRequest& request);
nlohmann::json to_json(const VehicleBelief& belief);
VehicleBelief parse_vehicle_belief(const nlohmann::json& belief, const std::string& path);
// Validates against the mission (its task ids, its home's UTM zone). Throws waverley::Error
// naming the field.
ReplanRequest parse_replan_request(const nlohmann::json& body, const Mission& mission);

// The "replan" object of the answer: how the new route was found.
struct ReplanSummary {
  std::string request_id;
  double budget_j = 0.0;  // replan_basis_j - energy_consumed_j, at least 0
  double energy_consumed_j = 0.0;
  double replan_basis_j = 0.0;
  SolveStatus status = SolveStatus::kFeasible;  // infeasible: the route is the leg home
  bool return_home = false;                     // no task affordable
  std::string at_node;  // the node the location was taken as; empty: none (null)
  int row_samples = 0;  // draws behind the legs from the location
  double row_s = 0.0, solve_s = 0.0, time_limit_s = 0.0, total_s = 0.0;
  bool kept_route = false;  // asked for more (reason spare), nothing better: the route is kept
};
nlohmann::json to_json(const ReplanSummary& summary);

}  // namespace waverley::protocol
