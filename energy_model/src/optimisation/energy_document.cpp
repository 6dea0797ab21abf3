#include "waverley/energy_model/energy_document.hpp"

#include "waverley/energy_model/cruise_speed.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/protocol/error.hpp"

namespace waverley::energy {

nlohmann::json energy_document(const protocol::Mission& mission, std::size_t v,
                               const ScenarioMatrix& matrix, bool include_scenarios) {
  const protocol::Vehicle& vehicle = mission.vehicles.at(v);
  nlohmann::json out = to_json(matrix, include_scenarios);
  const CruiseSpeed cruise = optimal_cruise_speed(vehicle.vessel);
  out["vehicle"] = vehicle.id;
  out["vessel"] = vehicle.vessel.name;
  out["mode"] = protocol::to_string(mission.planner.mode);
  out["seed"] = mission.planner.seed;
  out["cruise_speed_mps"] = vehicle.speed_mps();
  out["optimal_cruise_speed"] = {{"speed_mps", cruise.speed_mps},
                                 {"energy_per_m_j", cruise.energy_per_m_j},
                                 {"at_bound", cruise.at_bound}};
  return out;
}

std::size_t vehicle_index(const protocol::Mission& m, const std::string& id,
                          const std::string& field) {
  if (id.empty()) return 0;
  for (std::size_t i = 0; i < m.vehicles.size(); ++i) {
    if (m.vehicles[i].id == id) return i;
  }
  throw Error(ErrorCode::kNotFound, "no vehicle \"" + id + "\" in the mission", field);
}

}  // namespace waverley::energy
