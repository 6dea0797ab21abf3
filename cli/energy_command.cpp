// `waverley energy`: the Monte Carlo scenario matrix of a mission's vehicle, as JSON.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/energy_model/cruise_speed.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/protocol/error.hpp"

#include <iostream>
#include <memory>

namespace waverley::cli {
namespace {

struct EnergyArguments {
  MissionArguments mission;
  std::string vehicle;
  std::string out;
  bool include_scenarios = false;
};

std::size_t vehicle_index(const protocol::Mission& m, const std::string& id) {
  if (id.empty()) return 0;
  for (std::size_t i = 0; i < m.vehicles.size(); ++i) {
    if (m.vehicles[i].id == id) return i;
  }
  throw Error(ErrorCode::kNotFound, "no vehicle \"" + id + "\" in the mission", "--vehicle");
}

void run_energy(const EnergyArguments& a) {
  const protocol::Mission mission = a.mission.load();
  const std::size_t v = vehicle_index(mission, a.vehicle);
  const protocol::Vehicle& vehicle = mission.vehicles[v];

  energy::ScenarioMatrix matrix;
  {
    ProgressBar bar("energy legs");
    matrix = energy::build_mission_matrix(
        mission, v, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }
  nlohmann::json out = energy::to_json(matrix, a.include_scenarios);
  const energy::CruiseSpeed cruise = energy::optimal_cruise_speed(vehicle.vessel);
  out["vehicle"] = vehicle.id;
  out["vessel"] = vehicle.vessel.name;
  out["mode"] = protocol::to_string(mission.planner.mode);
  out["seed"] = mission.planner.seed;
  out["cruise_speed_mps"] = vehicle.speed_mps();
  out["optimal_cruise_speed"] = {{"speed_mps", cruise.speed_mps},
                                 {"energy_per_m_j", cruise.energy_per_m_j},
                                 {"at_bound", cruise.at_bound}};
  write_document(out.dump(1) + "\n", a.out);
  if (a.out.empty()) return;
  std::cerr << "wrote " << a.out << " (" << matrix.size() << " nodes, " << matrix.samples()
            << " samples, " << matrix.timings().total_s << " s)\n";
}

void add_energy_command(CLI::App& app) {
  auto args = std::make_shared<EnergyArguments>();
  CLI::App* c = app.add_subcommand(
      "energy",
      "Monte Carlo energy matrix of a mission: mean, std, skewness and scenario vectors of "
      "every leg between home and the tasks");
  args->mission.add_to(*c);
  c->add_option("--vehicle", args->vehicle, "Vehicle id (default: the mission's first)");
  c->add_option("--out", args->out, "Write the JSON here instead of stdout");
  c->add_flag("--include-scenarios", args->include_scenarios,
              "Also write the scenario vectors (scenarios_j[i][j][s])");
  c->callback([args] { run_energy(*args); });
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("energy", add_energy_command);

}  // namespace waverley::cli
