// `waverley sim`: plan a mission, then fly one vehicle's plan in simulation in this process (the
// onboard agent against the simulated plant, replans answered by the planner here). Events go to
// stderr as they happen, the summary to stdout; --out writes the agent's logs.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/agent/forecast_arguments.hpp"
#include "waverley/agent/supervisor_arguments.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/simulation/plant_arguments.hpp"

#include <cstdio>
#include <iostream>

namespace waverley::cli {
namespace {

struct SimArguments {
  MissionArguments mission;
  std::string vehicle, wind, current, heading_bias, out;
  std::string los = "pure-pursuit";
  std::optional<double> shore_range_m, battery_soc;
  agent::SupervisorArguments supervisor;
  double speedup = 0.0;
  double max_duration_s = 7200.0;
  bool nominal_plant = false;
  bool noiseless = false;
  bool quiet = false;
  agent::ForecastArguments forecast;
};

void run_sim(const SimArguments& a) {
  const protocol::Mission mission = a.mission.load();
  mission_sim::MissionSimOptions o;
  o.vehicle = a.vehicle;
  a.supervisor.apply(o.agent);
  if (a.shore_range_m) o.agent.shore_range_m = *a.shore_range_m;
  o.agent.los_law = a.los == "look-ahead" ? agent::LosLaw::kLookAhead : agent::LosLaw::kPurePursuit;
  o.plant.seed = a.mission.seed.value_or(mission.planner.seed);
  o.plant.draw_true_model = !a.nominal_plant;
  if (a.noiseless) o.plant.sensors.noise_scale = 0.0;
  if (a.battery_soc) o.plant.battery.initial_state_of_charge = *a.battery_soc;
  o.plant.weather = simulation::WeatherOptions::from(mission.environment);
  o.weather_from_mission = false;
  if (!a.wind.empty()) simulation::parse_wind_argument(a.wind, o.plant.weather);
  if (!a.current.empty()) simulation::parse_current_argument(a.current, o.plant.weather);
  if (!a.heading_bias.empty()) {
    simulation::parse_heading_bias_argument(a.heading_bias, o.plant.sensors);
  }
  a.forecast.apply(o.agent);
  if (const auto choice = a.forecast.choice()) {
    o.forecaster = [choice = *choice](const protocol::Vessel& v) { return choice.make(v); };
  }
  o.run.speedup = a.speedup;
  o.run.max_duration_s = a.max_duration_s;
  o.log_dir = a.out;

  agent::Agent::EventSink sink;
  if (!a.quiet) {
    sink = [](const nlohmann::json& event) { std::cerr << event.dump() << '\n'; };
  }
  mission_sim::MissionSimResult result;
  {
    ProgressBar bar("energy legs");
    result = mission_sim::simulate_mission(
        mission, o, sink, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }
  nlohmann::json out = result.summary.to_json();
  out["vehicle"] = result.plan.vehicles.empty()
                       ? ""
                       : (a.vehicle.empty() ? result.plan.vehicles.front().vehicle : a.vehicle);
  out["planning_s"] = result.planning_s;
  out["simulation_wall_s"] = result.simulation_s;
  out["mission_s"] = result.mission_s;
  if (!a.out.empty()) out["logs"] = a.out;
  std::cout << out.dump(2) << std::endl;
}

void add_sim_command(CLI::App& app) {
  const auto [c, args] = add_command<SimArguments>(
      app, "sim",
      "Plan a mission, then fly one vehicle's plan in simulation: the onboard agent (GNC, energy "
      "monitor, supervisor) against the simulated vessel, replans answered in process; events on "
      "stderr, the summary JSON on stdout",
      run_sim);
  args->mission.add_to(*c);
  c->add_option("--vehicle", args->vehicle, "The vehicle to fly (default: the first)");
  args->supervisor.add_to(*c);
  c->add_option("--los", args->los,
                "Guidance law: pure-pursuit (the paper's) or look-ahead (converges onto the leg)")
      ->check(CLI::IsMember({"pure-pursuit", "look-ahead"}));
  c->add_option("--wind", args->wind,
                "Real wind SPEED_MS,FROM_DEG[,GUST_MS] (default: the mission's forecast)");
  c->add_option("--current", args->current, "Real current SPEED_MS,TO_DEG (default: forecast)");
  c->add_option("--heading-bias", args->heading_bias,
                "IMU heading fault DEG[,START_S] (magnetic interference)");
  c->add_option("--battery-soc", args->battery_soc, "Initial state of charge (default 1)")
      ->check(CLI::Range(0.01, 1.0));
  c->add_option("--shore-range", args->shore_range_m,
                "Wi-Fi range from home in metres; replans beyond it fail (default 55; <= 0 "
                "unlimited)");
  c->add_option("--speedup", args->speedup,
                "Agent seconds per wall second (default 0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--max-duration", args->max_duration_s, "Mission time limit in seconds")
      ->check(CLI::PositiveNumber);
  c->add_flag("--nominal-plant", args->nominal_plant,
              "The plant uses the identified coefficients, not a draw from their uncertainty");
  c->add_flag("--noiseless", args->noiseless, "Sensors without noise");
  args->forecast.add_to(*c);
  c->add_flag("--quiet", args->quiet, "No events on stderr");
  c->add_option("--out", args->out, "Directory for timeseries.csv, events.jsonl, summary.json");
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("sim", add_sim_command);

}  // namespace waverley::cli
