// The scenario matrix of a set of nodes in the mission's trajectory mode: in flight mode the
// flight matrix (flight_matrix.hpp) with the calibration it was scaled by, otherwise the energy
// model's own matrix (paper or realistic legs). One entry point for the planner, `waverley
// energy` and POST /v1/energy, so that all three price a leg the same way.
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/energy_model/trajectory.hpp"
#include "waverley/flight_model/flight_matrix.hpp"
#include "waverley/protocol/mission.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace waverley::flight {

struct ModeMatrix {
  energy::ScenarioMatrix matrix;
  // What the legs were built with: in flight mode the paper-mode base the matrix is scaled from.
  energy::TrajectoryOptions trajectory;
  std::shared_ptr<const FlightCalibration> calibration;  // flight mode only
};

// `at_rest[i]`: node i is left from rest (home, a start, a hold); a waypoint is passed at speed.
// The vehicle gives the vessel and the cruise speed; the mission the weather and planner options.
// Flight mode: `calibration` (covering these nodes) is reused instead of flying the legs again;
// null: the calibration is measured.
ModeMatrix build_mode_matrix(const std::vector<energy::MatrixNode>& nodes,
                             const std::vector<bool>& at_rest, const protocol::Vehicle& vehicle,
                             const protocol::Mission& mission,
                             const energy::ProgressCallback& progress = {},
                             std::shared_ptr<const FlightCalibration> calibration = nullptr);

// energy::build_mission_matrix in any mode: home and the tasks of mission.vehicles[vehicle]
// (throws kInvalidField naming /vehicles when out of range).
energy::ScenarioMatrix build_mission_matrix(const protocol::Mission& mission, std::size_t vehicle,
                                            const energy::ProgressCallback& progress = {});

}  // namespace waverley::flight
