// Loading a mission for a CLI command: the mission file (native JSON or GeoJSON), an optional
// --vessel (a preset name or a JSON file) that supplies the vehicle when the file has none, and
// command-line overrides of the mission's planner options.
#pragma once

#include "waverley/campaign/campaign.hpp"
#include "waverley/protocol/mission.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace waverley::cli {

struct MissionArguments {
  std::string mission_path;
  std::string vessel;  // preset name or file; empty: the mission's own vehicles
  std::optional<double> budget_j;
  std::optional<int> samples, scenarios, threads;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> mode;  // paper | realistic

  // Adds --mission, --vessel, --budget, --samples, --scenarios, --mode, --seed, --threads.
  void add_to(CLI::App& command);
  protocol::Mission load() const;
};

// Writes a finished JSON document to `out_path`, or to stdout when it is empty; throws
// Error(kInvalidField, "--out") when the file cannot be written.
void write_document(const std::string& text, const std::string& out_path);

// Mission files for the campaign commands, each named by its file's stem (the reports' key);
// two files with one stem are refused, naming --mission.
std::vector<campaign::NamedMission> load_named_missions(const std::vector<std::string>& paths);

// The campaign commands' --weather: "forecast", "drift" or a weather file (an environment block,
// or a document with one); a bad file throws Error naming --weather.
campaign::WeatherCase campaign_weather(const std::string& text);
void add_weather_option(CLI::App& command, std::string& weather);
// The campaign commands' --battery-margin (CampaignOptions::battery_margin; < 0: the missions'
// own charge), and its check against every mission's batteries before anything is flown (Error
// naming --battery-margin).
void add_battery_margin_option(CLI::App& command, double& margin);
void check_battery_margin(const std::vector<campaign::NamedMission>& missions,
                          const campaign::CampaignOptions& options);

// A vessel from a preset name ("waverley-asv") or a JSON file.
protocol::Vessel load_vessel(const std::string& ref);

}  // namespace waverley::cli
