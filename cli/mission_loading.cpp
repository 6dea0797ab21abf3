#include "mission_loading.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

namespace waverley::cli {

void MissionArguments::add_to(CLI::App& c) {
  c.add_option("--mission", mission_path, "Mission file: native JSON or GeoJSON FeatureCollection")
      ->required();
  c.add_option("--vessel", vessel,
               "Vessel preset (waverley-asv, otter) or JSON file; supplies the vehicle when the "
               "mission lists none");
  c.add_option("--budget", budget_j,
               "Energy budget (J) of the --vessel vehicle (default: battery minus 20 % reserve)");
  c.add_option("--samples", samples, "Monte Carlo samples behind each leg's mean/std/skewness")
      ->check(CLI::PositiveNumber);
  c.add_option("--scenarios", scenarios, "Scenario vectors kept per leg (<= samples)")
      ->check(CLI::NonNegativeNumber);
  c.add_option("--mode", mode,
               "Leg model: flight (the agent's guidance and control flown over the vessel "
               "model; the default), paper (straight legs at constant speed) or realistic")
      ->check(CLI::IsMember({"flight", "paper", "realistic"}));
  c.add_option("--seed", seed, "Random seed of the Monte Carlo draws");
  c.add_option("--threads", threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
}

void write_document(const std::string& text, const std::string& out_path) {
  if (out_path.empty()) {
    std::cout << text;
    return;
  }
  std::ofstream file(out_path);
  if (!(file << text)) throw Error(ErrorCode::kInvalidField, "cannot write the file", "--out");
}

std::vector<campaign::NamedMission> load_named_missions(const std::vector<std::string>& paths) {
  std::vector<campaign::NamedMission> out;
  for (const std::string& path : paths) {
    campaign::NamedMission m{std::filesystem::path(path).stem().string(),
                             protocol::read_mission_file(path)};
    for (const auto& other : out) {
      if (other.name == m.name) {
        throw Error(ErrorCode::kInvalidField, "two missions named \"" + m.name + "\"", "--mission");
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

protocol::Vessel load_vessel(const std::string& ref) {
  return protocol::parse_vessel(protocol::default_vessel_resolver(".")(ref));
}

protocol::Mission MissionArguments::load() const {
  protocol::MissionParseOptions options;
  const auto dir = std::filesystem::path(mission_path).parent_path().string();
  options.resolve_vessel = protocol::default_vessel_resolver(dir.empty() ? "." : dir);
  if (!vessel.empty()) options.default_vessel = load_vessel(vessel);
  options.default_budget_j = budget_j;
  protocol::Mission mission =
      protocol::parse_mission(protocol::read_json_file(mission_path), options);
  protocol::PlannerOptions& p = mission.planner;
  if (samples) p.samples = *samples;
  if (scenarios) p.scenarios = *scenarios;
  if (p.scenarios > p.samples) {
    throw Error(ErrorCode::kInvalidField,
                "expected at most --samples (" + std::to_string(p.samples) + ")", "--scenarios");
  }
  if (threads) p.threads = *threads;
  if (seed) p.seed = *seed;
  if (mode) p.mode = *protocol::trajectory_mode(*mode);
  return mission;
}

campaign::WeatherCase campaign_weather(const std::string& text) {
  campaign::WeatherCase w;
  if (text == "forecast") return w;
  if (text == "drift") {
    w.kind = campaign::WeatherKind::kDrift;
    return w;
  }
  // Anything else is a weather file: an environment block, or a mission-like document with one.
  const nlohmann::json doc = protocol::read_json_file(text);
  w.kind = campaign::WeatherKind::kFile;
  w.file = text;
  try {
    w.environment = doc.contains("environment")
                        ? protocol::parse_environment(doc.at("environment"), "/environment")
                        : protocol::parse_environment(doc);
  } catch (const Error& e) {
    throw Error(e.code(), "in weather file \"" + text + "\": " + std::string(e.what()),
                "--weather");
  }
  return w;
}

void add_weather_option(CLI::App& command, std::string& weather) {
  command
      .add_option("--weather", weather,
                  "The real weather: forecast (a draw of the forecast's uncertainty), drift (2 "
                  "m/s more wind from 45 degrees further round, then drawn) or a weather file (an "
                  "environment block as in a mission)")
      ->capture_default_str();
}

void add_battery_margin_option(CLI::App& command, double& margin) {
  command
      .add_option("--battery-margin", margin,
                  "Launch every vehicle with (1 + M) x its budget in the battery (its "
                  "state_of_charge set so): a campaign near the battery whatever charge the "
                  "missions give; negative: the missions' own charge")
      ->capture_default_str();
}

void check_battery_margin(const std::vector<campaign::NamedMission>& missions,
                          const campaign::CampaignOptions& options) {
  for (const campaign::NamedMission& m : missions) {
    try {
      campaign::launched_mission(m.mission, options);
    } catch (const Error& e) {
      throw Error(e.code(), m.name + ": " + e.message(), "--battery-margin");
    }
  }
}

}  // namespace waverley::cli
