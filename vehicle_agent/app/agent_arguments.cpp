#include "agent_arguments.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/simulation/plant_arguments.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>

namespace waverley::agent {

void AgentArguments::add_to(CLI::App& app) {
  app.add_option("--server", server, "Planning server URL, e.g. http://127.0.0.1:8080")->required();
  auto* t = app.add_option("--token", token, "This vehicle's bearer token");
  auto* tf = app.add_option("--token-file", token_file,
                            "File whose first line is the token (keeps it out of `ps`)");
  t->excludes(tf);
  app.add_option("--mission", mission, "Mission id, as POST /v1/missions returned it")->required();
  app.add_option("--vehicle", vehicle, "This vehicle's id in the mission")->required();
  app.add_option("--ca-file", ca_file, "HTTPS: PEM bundle to verify the server with");
  app.add_flag("--sim", sim,
               "Drive the simulated vessel (this build has no hardware driver, so it is required)");
  app.add_option("--vessel", vessel, "Vessel preset or JSON file (default waverley-asv)");
  app.add_option("--wind", wind, "Simulated wind SPEED_MS,FROM_DEG[,GUST_MS]");
  app.add_option("--current", current, "Simulated current SPEED_MS,TO_DEG");
  app.add_option("--heading-bias", heading_bias, "Simulated IMU heading fault DEG[,START_S]");
  app.add_option("--battery-soc", battery_soc, "Simulated initial state of charge (default 1)")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--seed", seed, "Simulation seed: true coefficients and noise (default 1)");
  app.add_option("--speedup", speedup,
                 "Agent seconds per wall second (default 1: real time; 0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log", log_dir, "Directory for timeseries.csv, events.jsonl, summary.json");
  app.add_option("--shore-range", shore_range_m,
                 "Wi-Fi range from home in metres (default 55; <= 0: unlimited)");
  app.add_option("--los", los,
                 "Guidance law: pure-pursuit (the paper's) or look-ahead (converges onto the leg)")
      ->check(CLI::IsMember({"pure-pursuit", "look-ahead"}));
  supervisor.add_to(app);
  forecast.add_to(app);
  app.add_option("--max-duration", max_duration_s, "Mission time limit, agent seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--plan-timeout", plan_timeout_s, "Wall seconds to wait for the first plan")
      ->check(CLI::PositiveNumber);
  app.add_flag("--nominal-plant", nominal_plant,
               "Simulated vessel with the identified coefficients instead of a draw");
}

std::string AgentArguments::bearer_token() const {
  if (token_file.empty()) return token;
  std::ifstream in(token_file);
  std::string line;
  if (!in || !std::getline(in, line) || line.empty()) {
    throw Error(ErrorCode::kInvalidField, "cannot read a token from \"" + token_file + "\"",
                "--token-file");
  }
  return line;
}

HttpLinkOptions AgentArguments::link_options() const {
  HttpLinkOptions o;
  o.server_url = server;
  o.token = bearer_token();
  o.mission = mission;
  o.vehicle = vehicle;
  o.ca_file = ca_file;
  // The link's periods are wall time; the agent's 1 Hz telemetry arrives `speedup` times faster.
  if (speedup > 1.0) o.telemetry_period_s = std::max(0.05, 1.0 / speedup);
  return o;
}

simulation::PlantOptions AgentArguments::plant_options(const OnboardPlan& plan) const {
  simulation::PlantOptions o;
  o.seed = seed;
  o.draw_true_model = !nominal_plant;
  if (!wind.empty()) simulation::parse_wind_argument(wind, o.weather);
  if (!current.empty()) simulation::parse_current_argument(current, o.weather);
  if (!heading_bias.empty()) simulation::parse_heading_bias_argument(heading_bias, o.sensors);
  if (battery_soc) o.battery.initial_state_of_charge = *battery_soc;
  const Eigen::Vector3d pose = launch_pose(plan);
  o.initial_x_m = pose.x();
  o.initial_y_m = pose.y();
  o.initial_psi_rad = pose.z();
  return o;
}

AgentOptions AgentArguments::agent_options() const {
  AgentOptions o;
  o.shore_range_m = shore_range_m;
  o.los_law = los == "look-ahead" ? LosLaw::kLookAhead : LosLaw::kPurePursuit;
  supervisor.apply(o);
  forecast.apply(o);
  o.telemetry_epoch_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return o;
}

RunOptions AgentArguments::run_options() const {
  RunOptions o;
  o.speedup = speedup;
  o.max_duration_s = max_duration_s;
  return o;
}

}  // namespace waverley::agent
