// From a mission to the scenario matrix of one of its vehicles: nodes are the home (index 0)
// followed by the tasks in file order; the trajectory options come from the vehicle's vessel,
// its cruise speed and the mission's planner options.
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

namespace waverley::energy {

// Home first ("home"), then the tasks in the mission's order.
std::vector<MatrixNode> mission_nodes(const protocol::Mission& mission);

ScenarioMatrixOptions matrix_options(const protocol::PlannerOptions& planner);

// The matrix for mission.vehicles[vehicle] (throws kInvalidField naming /vehicles when out of
// range).
ScenarioMatrix build_mission_matrix(const protocol::Mission& mission, std::size_t vehicle,
                                    const ProgressCallback& progress = {});

// Summary JSON: nodes, mean_j, std_j, skewness (n x n, row = from), samples, scenarios, the
// normality summary and timings. With `include_scenarios`, also scenarios_j [i][j][s].
nlohmann::json to_json(const ScenarioMatrix& matrix, bool include_scenarios = false);

}  // namespace waverley::energy
