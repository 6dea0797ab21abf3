// Mission wire types: vehicles, tasks with rewards, home (rendezvous), environment and planner
// options. After parsing, every position is known both in WGS-84 and in local metres about home.
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/vessel.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace waverley::protocol {

inline constexpr int kProtocolVersion = 1;

struct Position {
  LatLon geo;
  LocalPoint local;
};

enum class TaskKind { kWaypoint, kHold };

struct Task {
  std::string id;
  Position position;
  double reward = 0.0;
  TaskKind kind = TaskKind::kWaypoint;
  double hold_s = 0.0;  // kHold only: station-keeping duration
};

struct Vehicle {
  std::string id;
  Vessel vessel;
  std::string vessel_ref;  // the preset or file name the vessel came from, if any
  // Usable energy in this mission. Exactly one of budget_j / reserve_fraction is given in the
  // file; after parsing budget_j is always set (the launch energy * (1 - reserve) when a reserve
  // is given), and it is at most the launch energy.
  double budget_j = 0.0;
  std::optional<double> reserve_fraction;
  // The battery's state of charge at launch, (0, 1]: a battery not fully charged holds this
  // fraction of the vessel's capacity, which is what the supervisor's H_b then is.
  double state_of_charge = 1.0;
  Position start;                          // defaults to the mission home
  std::optional<double> cruise_speed_mps;  // overrides vessel.control.cruise_speed_mps
  double battery_capacity_j() const { return vessel.battery.capacity_j; }
  // The energy in the battery at launch (and its spread): capacity x state of charge.
  double launch_energy_j() const { return state_of_charge * vessel.battery.capacity_j; }
  double launch_energy_std_j() const { return state_of_charge * vessel.battery.capacity_std_j; }
  double speed_mps() const { return cruise_speed_mps.value_or(vessel.control.cruise_speed_mps); }
};

// Wind is given as the direction it blows FROM (meteorological, degrees clockwise from north);
// current as the direction it flows TO (oceanographic). Gust level is the standard deviation of
// the wind speed about its mean.
struct Environment {
  double wind_speed_mps = 0.0;
  double wind_from_deg = 0.0;
  double gust_mps = 0.0;
  double current_speed_mps = 0.0;
  double current_to_deg = 0.0;
  // Forecast uncertainty of the means (per Monte Carlo scenario draw).
  double wind_speed_sigma = 0.2;  // sigma of the log of the wind-speed factor
  double wind_direction_sigma_deg = 10.0;
  double current_speed_sigma = 0.2;
  double current_direction_sigma_deg = 10.0;
};

// How leg energies are modelled. kFlight (the default): the onboard agent's own guidance and
// control flown over the vessel model (flight_model/), what the vehicle will actually do; every
// planned route is then flown in every scenario. kPaper: the paper's straight legs at constant
// speed with instant turns (for comparison with the paper). kRealistic: idealised turn-in-place
// and speed-ramp profiles (the earlier model; kept for comparison).
enum class TrajectoryMode { kPaper, kRealistic, kFlight };
enum class RiskMode { kExpected, kGaussian, kScenarios };
// The onboard supervisor's checks: kBelief (the default) on a belief of the remaining route's
// energy that learns from what the vehicle measures, with a point of safe return and the
// battery's usable energy; kPaper the paper's survival functions S_b, S_p, S_t (to reproduce
// the trials). vehicle_agent/README.md says what each check does.
enum class SupervisorChecks { kBelief, kPaper };

// What a route must keep. The budget, the operator's: its expected energy within it (kExpected,
// the default) or P(route energy > budget) <= alpha (kGaussian, kScenarios). And, in flight
// mode, running out: P(route energy > the battery's usable energy) <= run_out_alpha, the usable
// energy being what the battery delivers before its terminal voltage under the hotel load
// reaches the cut-off (V_lim or the ESCs' floor; energy_model/battery_model.hpp), with the
// thrust the ESCs throttle near it flown in the route flights; < 0 leaves it unbounded.
struct RiskOptions {
  RiskMode mode = RiskMode::kExpected;
  double alpha = 0.05;  // max P(route energy > budget)
  double run_out_alpha = 0.001;
};

struct PlannerOptions {
  TrajectoryMode mode = TrajectoryMode::kFlight;
  int samples = 10000;   // Monte Carlo samples behind means/std/skew
  int scenarios = 1000;  // stored scenario vectors per leg (<= samples)
  // Flight mode: the Monte Carlo worlds (draws 0 .. route_scenarios - 1, the matrix's first) every
  // planned route is flown in, its exact evaluation.
  int route_scenarios = 128;
  // Flight mode: tasks on no route tried, per route, for the budget the flights leave unused
  // (the matrix prices a leg without knowing how the vehicle arrives); 0 keeps the solver's
  // routes as repaired. Each try costs a probe flight and, if it fits, a full evaluation.
  int fill_attempts = 3;
  std::uint64_t seed = 1;
  int threads = 0;  // 0 = hardware concurrency
  double time_limit_s = 2.0;
  RiskOptions risk;
  // Supervisor settings carried with the plan (negative disables a check): delta_b, delta_p,
  // delta_t as in the paper; delta_r the point of safe return (belief checks: home when
  // P(usable energy left >= the energy home from here) < delta_r).
  SupervisorChecks checks = SupervisorChecks::kBelief;
  double delta_b = 0.5, delta_p = 0.85, delta_t = -1.0, delta_r = 0.99;
  // Expected heading change at the start of a leg in realistic mode (unknown to a matrix entry:
  // pi/2 is the mean turn for uniformly distributed incoming headings).
  double expected_turn_rad = 1.5707963267948966;
};

struct Mission {
  int version = kProtocolVersion;
  std::string name;
  LatLon home_geo;  // rendezvous; origin of the local frame
  std::vector<Vehicle> vehicles;
  std::vector<Task> tasks;
  // true: the tasks must be visited in the listed order (e.g. a survey pattern); the planner
  // may still drop tasks the budget cannot reach, but never reorders.
  bool ordered = false;
  Environment environment;
  PlannerOptions planner;
};

// The enums' names on the wire (core/enum_names.hpp: core::name_of, core::parse).
inline constexpr core::EnumName<TaskKind> kTaskKindNames[] = {{TaskKind::kWaypoint, "waypoint"},
                                                              {TaskKind::kHold, "hold"}};
constexpr const auto& enum_names(TaskKind) { return kTaskKindNames; }
inline constexpr core::EnumName<TrajectoryMode> kTrajectoryModeNames[] = {
    {TrajectoryMode::kFlight, "flight"},
    {TrajectoryMode::kPaper, "paper"},
    {TrajectoryMode::kRealistic, "realistic"}};
constexpr const auto& enum_names(TrajectoryMode) { return kTrajectoryModeNames; }
inline constexpr core::EnumName<RiskMode> kRiskModeNames[] = {{RiskMode::kExpected, "expected"},
                                                              {RiskMode::kGaussian, "gaussian"},
                                                              {RiskMode::kScenarios, "scenarios"}};
constexpr const auto& enum_names(RiskMode) { return kRiskModeNames; }
inline constexpr core::EnumName<SupervisorChecks> kSupervisorChecksNames[] = {
    {SupervisorChecks::kBelief, "belief"}, {SupervisorChecks::kPaper, "paper"}};
constexpr const auto& enum_names(SupervisorChecks) { return kSupervisorChecksNames; }

inline std::string_view to_string(TaskKind k) { return core::name_of(k); }
inline std::string_view to_string(TrajectoryMode m) { return core::name_of(m); }
inline std::string_view to_string(RiskMode m) { return core::name_of(m); }
inline std::string_view to_string(SupervisorChecks c) { return core::name_of(c); }
// The mode named `name` on the wire ("paper", "realistic", "flight"), if any.
inline std::optional<TrajectoryMode> trajectory_mode(std::string_view name) {
  return core::parse<TrajectoryMode>(name);
}

}  // namespace waverley::protocol
