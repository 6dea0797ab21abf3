#include "waverley/flight_model/mode_matrix.hpp"

#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/protocol/error.hpp"

#include <string>

namespace waverley::flight {

ModeMatrix build_mode_matrix(const std::vector<energy::MatrixNode>& nodes,
                             const std::vector<bool>& at_rest, const protocol::Vehicle& vehicle,
                             const protocol::Mission& mission,
                             const energy::ProgressCallback& progress,
                             std::shared_ptr<const FlightCalibration> calibration) {
  ModeMatrix out;
  out.trajectory =
      energy::TrajectoryOptions::from(vehicle.vessel, vehicle.speed_mps(), mission.planner);
  const energy::ScenarioMatrixOptions matrix = energy::matrix_options(mission.planner);
  if (mission.planner.mode != protocol::TrajectoryMode::kFlight) {
    out.matrix = energy::build_scenario_matrix(nodes, vehicle.vessel, mission.environment,
                                               out.trajectory, matrix, progress);
    return out;
  }
  if (!calibration) {
    FlightMatrixOptions flight;
    flight.threads = mission.planner.threads;
    calibration = std::make_shared<const FlightCalibration>(calibrate_flights(
        nodes, at_rest, vehicle.vessel, mission.environment, out.trajectory, flight));
  }
  out.matrix = build_flight_matrix(nodes, vehicle.vessel, mission.environment, out.trajectory,
                                   matrix, *calibration, progress);
  out.calibration = std::move(calibration);
  return out;
}

energy::ScenarioMatrix build_mission_matrix(const protocol::Mission& mission, std::size_t vehicle,
                                            const energy::ProgressCallback& progress) {
  if (vehicle >= mission.vehicles.size()) {
    throw Error(ErrorCode::kInvalidField,
                "expected a vehicle index below " + std::to_string(mission.vehicles.size()),
                "/vehicles");
  }
  const std::vector<energy::MatrixNode> nodes = energy::mission_nodes(mission);
  std::vector<bool> at_rest(nodes.size(), true);
  for (std::size_t i = 1; i < nodes.size(); ++i) at_rest[i] = nodes[i].hold_s > 0.0;
  return build_mode_matrix(nodes, at_rest, mission.vehicles[vehicle], mission, progress).matrix;
}

}  // namespace waverley::flight
