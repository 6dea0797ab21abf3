#include "waverley/mission_sim/simulate.hpp"

#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>

namespace waverley::mission_sim {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The vehicle named (the first when `id` is empty).
const protocol::Vehicle* find_vehicle(const protocol::Mission& mission, const std::string& id) {
  if (mission.vehicles.empty()) throw Error(ErrorCode::kInvalidField, "no vehicles", "/vehicles");
  if (id.empty()) return &mission.vehicles.front();
  for (const protocol::Vehicle& v : mission.vehicles) {
    if (v.id == id) return &v;
  }
  throw Error(ErrorCode::kNotFound, "the mission has no vehicle \"" + id + "\"", "--vehicle");
}

}  // namespace

bool MissionSimOptions::IsValid(std::string* error) const {
  if (plant_battery_capacity_j && !(*plant_battery_capacity_j > 0.0)) {
    if (error) *error = "plant_battery_capacity_j must be > 0";
    return false;
  }
  return agent.IsValid(error) && plant.IsValid(error) && run.IsValid(error);
}

MissionSimResult simulate_mission(const protocol::Mission& mission,
                                  const MissionSimOptions& options,
                                  const agent::Agent::EventSink& events,
                                  const planner::PlanProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("simulation options: " + error);
  const protocol::Vehicle* vehicle = find_vehicle(mission, options.vehicle);

  const auto plan_start = std::chrono::steady_clock::now();
  auto shared = std::make_shared<const protocol::Mission>(mission);
  planner::PlannedMission planned = planner::plan_mission_with_state(*shared, progress);
  const double planning_s = seconds_since(plan_start);
  MissionSimOptions fly = options;
  fly.vehicle = vehicle->id;
  MissionSimResult result = fly_plan(shared, std::move(planned), fly, events);
  result.planning_s = planning_s;
  return result;
}

MissionSimResult fly_plan(std::shared_ptr<const protocol::Mission> shared,
                          planner::PlannedMission planned, const MissionSimOptions& options,
                          const agent::Agent::EventSink& events) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("simulation options: " + error);
  const protocol::Mission& mission = *shared;
  const protocol::Vehicle* vehicle = find_vehicle(mission, options.vehicle);
  MissionSimResult result;
  result.plan = planned.plan;
  InProcessLink link(shared, std::move(planned), vehicle->id);
  if (options.prepare_link) options.prepare_link(link);
  const nlohmann::json document = link.plan_document();

  simulation::PlantOptions plant_options = options.plant;
  if (options.weather_from_mission) {
    plant_options.weather = simulation::WeatherOptions::from(mission.environment);
  }
  const Eigen::Vector3d pose = agent::launch_pose(agent::parse_onboard_plan(document));
  plant_options.initial_x_m = pose.x();
  plant_options.initial_y_m = pose.y();
  plant_options.initial_psi_rad = pose.z();
  // The vehicle launches with the charge its mission says; options may make it lower still (a
  // battery the plan does not know is low), never higher.
  plant_options.battery.initial_state_of_charge =
      std::min(plant_options.battery.initial_state_of_charge, vehicle->state_of_charge);
  protocol::Vessel real_vessel = options.plant_vessel.value_or(vehicle->vessel);
  if (options.plant_battery_capacity_j) {
    real_vessel.battery.capacity_j = *options.plant_battery_capacity_j;
  }
  simulation::SimulatedPlant plant(real_vessel, plant_options);

  std::optional<agent::AgentLog> log;
  if (!options.log_dir.empty()) {
    log.emplace(options.log_dir, static_cast<int>(vehicle->vessel.thrusters.size()));
  }
  agent::Agent onboard(vehicle->vessel, document, plant, link, options.agent,
                       log ? &*log : nullptr);
  if (events) onboard.set_event_sink(events);
  std::unique_ptr<agent::EnergyForecaster> forecaster;
  if (options.forecaster) {
    forecaster = options.forecaster(vehicle->vessel);
    onboard.set_forecaster(forecaster.get());
  }
  const auto sim_start = std::chrono::steady_clock::now();
  result.mission_s = agent::run_agent(onboard, options.run);
  result.simulation_s = seconds_since(sim_start);
  result.summary = onboard.summary();
  result.final_state_of_charge = plant.battery().state_of_charge();
  result.battery_capacity_j = plant.battery().capacity_j();
  if (log) log->summary(result.summary.to_json());
  return result;
}

}  // namespace waverley::mission_sim
