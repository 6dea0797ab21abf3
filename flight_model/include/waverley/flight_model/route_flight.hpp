// What the vehicle will fly, as the planner predicts it: the onboard agent's own pilot (LOS
// guidance, autopilot and DP PIDs, thrust allocation, duty cycles; agent::Pilot) over the vessel
// physics of one world (simulation::VesselPhysics: the hull, thrusters with lag and the ESCs'
// current limit, the battery, gusts and current), with the true state as its navigation. The
// stops are flown as the agent flies a plan: on entering a stop's radius of acceptance a hold
// stop keeps station there (DP, at the arrival heading) for its hold_s, and the next leg starts
// from wherever the vehicle then is, with the heading and speed it has. A leg's energy is what
// the agent's monitor counts for its task: terminal energy (thrusters and hotel load) from the
// end of the previous task to the end of this one, its hold included.
#pragma once

#include "waverley/agent/los_guidance.hpp"
#include "waverley/core/enum_names.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/flight_model/navigation_error.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"
#include "waverley/simulation/vessel_physics.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace waverley::flight {

struct RouteStop {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // local ENU metres
  double hold_s = 0.0;                                   // > 0: station keeping on arrival
};

struct FlightOptions {
  double control_rate_hz = 0.0;  // 0: the vessel's control.rate_hz (the agent's loop rate)
  // Physics steps per control tick. 2 at 20 Hz (40 Hz RK4) keeps a leg's energy within 0.1 % of
  // the simulated plant's 120 Hz (tests/flight_model).
  int physics_steps_per_tick = 1;
  agent::LosLaw los_law = agent::LosLaw::kPurePursuit;
  // A leg that has not arrived after this long is given up: the vessel cannot make way (a
  // current stronger than it, or a stop it circles).
  double max_leg_s = 1800.0;
  // The navigation error the pilot flies with (navigation_error.hpp); null: the true state.
  const NavigationErrorModel* navigation_error = nullptr;
  std::uint64_t navigation_seed = 1, navigation_stream = 0;  // its random stream
  // The flight starts the mission: the filter has just initialised, and its start-up error
  // plays first (a replan's flight starts with the filter long settled).
  bool navigation_from_start = false;

  bool IsValid(std::string* why) const;
};

struct LegFlight {
  double energy_j = 0.0;
  double duration_s = 0.0;
  bool finished = false;    // arrived (and held) in time
  energy::VesselState end;  // where the leg ended
};

enum class FlightStatus {
  kCompleted,        // every stop reached
  kLegTimedOut,      // a leg did not arrive within max_leg_s
  kBatteryDepleted,  // the battery could no longer deliver
};
inline constexpr core::EnumName<FlightStatus> kFlightStatusNames[] = {
    {FlightStatus::kCompleted, "completed"},
    {FlightStatus::kLegTimedOut, "leg_timed_out"},
    {FlightStatus::kBatteryDepleted, "battery_depleted"},
};
constexpr const auto& enum_names(FlightStatus) { return kFlightStatusNames; }
const char* to_string(FlightStatus status);

struct FlightResult {
  FlightStatus status = FlightStatus::kCompleted;
  std::vector<LegFlight> legs;  // one per stop flown; the last is unfinished unless completed
  double energy_j() const;
  double duration_s() const;
};

// Flies `stops` in order from `start`. Throws std::invalid_argument for invalid options or
// world, waverley::Error for a vessel whose allocation is invalid.
FlightResult fly_route(const protocol::Vessel& vessel, const simulation::WorldSpec& world,
                       const energy::VesselState& start, std::span<const RouteStop> stops,
                       const FlightOptions& options = {});

// The world of Monte Carlo scenario `index` of `seed`: the vessel and the weather as that
// scenario drew them (energy::draw_scenario, the planner's common random numbers, so the same
// world for every leg and vehicle), the forecast's gust level on the drawn mean wind with gusts
// from the scenario's own stream, and a full battery of the vessel's nominal capacity.
simulation::WorldSpec scenario_world(const protocol::Vessel& vessel,
                                     const protocol::Environment& environment, std::uint64_t seed,
                                     std::uint64_t index);
// The identified vessel in the forecast's mean weather, deterministic: gusts are replaced by a
// steady wind at their root-mean-square speed sqrt(V^2 + sigma^2), which keeps the mean of the
// quadratic wind load.
simulation::WorldSpec nominal_world(const protocol::Vessel& vessel,
                                    const protocol::Environment& environment);

// At rest at `position` facing `toward` (how a vehicle is launched, and how a leg from a hold
// that knows no better heading starts).
energy::VesselState at_rest_facing(const Eigen::Vector2d& position, const Eigen::Vector2d& toward);

}  // namespace waverley::flight
