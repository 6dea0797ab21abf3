// A mission in simulation, in one process: plan it, then fly one vehicle's plan with the onboard
// agent against the simulated plant, the shore answered by the in-process link. The same agent
// code as `waverley-agent`, the same logs; as fast as the CPU allows unless paced.
#pragma once

#include "waverley/agent/agent.hpp"
#include "waverley/agent/agent_runner.hpp"
#include "waverley/mission_sim/in_process_link.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/simulation/plant.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace waverley::mission_sim {

struct MissionSimOptions {
  std::string vehicle;  // empty: the mission's first vehicle
  agent::AgentOptions agent;
  // The plant's seed, battery, sensors and weather. Its initial pose is the plan's start, facing
  // the first task; its initial state of charge the lower of battery.initial_state_of_charge
  // and the mission vehicle's state_of_charge.
  simulation::PlantOptions plant;
  // true: the plant's weather is the mission's environment (the forecast was right); false:
  // plant.weather as given (weather the planner did not know).
  bool weather_from_mission = true;
  // The real battery's capacity when it differs from the vessel file's: the file's capacity is
  // the supervisor's usable capacity H_b, which may keep a reserve. Empty: the file's.
  std::optional<double> plant_battery_capacity_j;
  // The real vessel the plant draws its truth from (with plant.seed), when the plan was made
  // with another belief than the mission's vessel (campaigns: every policy flies the same world
  // whatever it planned with). Empty: the mission vehicle's vessel.
  std::optional<protocol::Vessel> plant_vessel;
  agent::RunOptions run{0.0, 7200.0, nullptr, {}};
  std::string log_dir;  // empty: no logs
  // The energy forecaster the agent's forecast checks use (agent.hpp, set_forecaster): built
  // for the vehicle's vessel for each run. Empty: none.
  std::function<std::unique_ptr<agent::EnergyForecaster>(const protocol::Vessel&)> forecaster;
  // Called with the link before the run, e.g. to script operator commands or a shore outage.
  std::function<void(InProcessLink&)> prepare_link;

  bool IsValid(std::string* error) const;
};

struct MissionSimResult {
  planner::Plan plan;  // the initial plan
  agent::AgentSummary summary;
  double planning_s = 0.0;    // wall
  double simulation_s = 0.0;  // wall, the agent and plant only
  double mission_s = 0.0;     // agent time when the run ended
  // The real battery at the end (it only discharges, so this is the run's minimum), and its
  // usable capacity, J.
  double final_state_of_charge = 1.0;
  double battery_capacity_j = 0.0;
};

// Throws waverley::Error for a mission that cannot be planned or an unknown vehicle,
// std::invalid_argument for invalid options.
MissionSimResult simulate_mission(const protocol::Mission& mission,
                                  const MissionSimOptions& options,
                                  const agent::Agent::EventSink& events = {},
                                  const planner::PlanProgress& progress = {});

// Flies an existing plan (planned once, flown many times: campaigns, calibration); replans are
// answered from `planned`'s state, which flights of one plan may share (replans only read a
// built state). planning_s is 0.
MissionSimResult fly_plan(std::shared_ptr<const protocol::Mission> mission,
                          planner::PlannedMission planned, const MissionSimOptions& options,
                          const agent::Agent::EventSink& events = {});

}  // namespace waverley::mission_sim
