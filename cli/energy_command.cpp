// `waverley energy`: the Monte Carlo scenario matrix of a mission's vehicle, as JSON.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/energy_model/energy_document.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/flight_model/mode_matrix.hpp"

#include <iostream>

namespace waverley::cli {
namespace {

struct EnergyArguments {
  MissionArguments mission;
  std::string vehicle;
  std::string out;
  bool include_scenarios = false;
};

void run_energy(const EnergyArguments& a) {
  const protocol::Mission mission = a.mission.load();
  const std::size_t v = energy::vehicle_index(mission, a.vehicle, "--vehicle");

  energy::ScenarioMatrix matrix;
  {
    ProgressBar bar("energy legs");
    matrix = flight::build_mission_matrix(
        mission, v, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }
  // The same document POST /v1/energy answers.
  const nlohmann::json out = energy::energy_document(mission, v, matrix, a.include_scenarios);
  write_document(out.dump(1) + "\n", a.out);
  if (a.out.empty()) return;
  std::cerr << "wrote " << a.out << " (" << matrix.size() << " nodes, " << matrix.samples()
            << " samples, " << matrix.timings().total_s << " s)\n";
}

void add_energy_command(CLI::App& app) {
  const auto [c, args] = add_command<EnergyArguments>(
      app, "energy",
      "Monte Carlo energy matrix of a mission: mean, std, skewness and scenario vectors of "
      "every leg between home and the tasks",
      run_energy);
  args->mission.add_to(*c);
  c->add_option("--vehicle", args->vehicle, "Vehicle id (default: the mission's first)");
  c->add_option("--out", args->out, "Write the JSON here instead of stdout");
  c->add_flag("--include-scenarios", args->include_scenarios,
              "Also write the scenario vectors (scenarios_j[i][j][s])");
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("energy", add_energy_command);

}  // namespace waverley::cli
