// The command line of waverley-agent and what it turns into: the link, plant, agent and run
// options.
#pragma once

#include "waverley/agent/agent.hpp"
#include "waverley/agent/agent_runner.hpp"
#include "waverley/agent/forecast_arguments.hpp"
#include "waverley/agent/http_link.hpp"
#include "waverley/agent/supervisor_arguments.hpp"
#include "waverley/simulation/plant.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace waverley::agent {

struct AgentArguments {
  std::string server, token, token_file, mission, vehicle, ca_file;
  bool sim = false;
  std::string vessel = "waverley-asv";
  std::string wind, current, heading_bias;
  std::uint64_t seed = 1;
  double speedup = 1.0;
  std::string log_dir;
  double shore_range_m = 55.0;
  std::string los = "pure-pursuit";
  std::optional<double> battery_soc;
  SupervisorArguments supervisor;
  double max_duration_s = 7200.0;
  double plan_timeout_s = 120.0;
  bool nominal_plant = false;
  ForecastArguments forecast;

  void add_to(CLI::App& app);
  std::string bearer_token() const;  // --token, or the first line of --token-file
  HttpLinkOptions link_options() const;
  simulation::PlantOptions plant_options(const OnboardPlan& plan) const;
  AgentOptions agent_options() const;
  RunOptions run_options() const;
};

}  // namespace waverley::agent
