// The document `waverley energy` prints and POST /v1/energy answers, built in one place so that
// both give the same JSON for the same mission: to_json(ScenarioMatrix) plus the vehicle, its
// vessel, the trajectory mode, the seed, the cruise speed used and the energy-optimal one.
// Part of waverley_optimisation (the optimal cruise speed needs NLopt).
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

namespace waverley::energy {

// `matrix` is build_mission_matrix(mission, vehicle, ...).
nlohmann::json energy_document(const protocol::Mission& mission, std::size_t vehicle,
                               const ScenarioMatrix& matrix, bool include_scenarios);

// The index of the vehicle whose id is `id` (0 for an empty id); throws Error(kNotFound) naming
// `field` when the mission has no such vehicle.
std::size_t vehicle_index(const protocol::Mission& mission, const std::string& id,
                          const std::string& field);

}  // namespace waverley::energy
