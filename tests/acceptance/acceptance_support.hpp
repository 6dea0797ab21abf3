// Shared by the acceptance scenarios of issue 5: the example missions (edited per scenario),
// what a run's events say, and one in-process run.
#pragma once

#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

namespace waverley::acceptance {

inline nlohmann::json example_mission(const std::string& name) {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/" + name + ".geojson");
  return nlohmann::json::parse(in);
}

inline protocol::Mission parse(const nlohmann::json& document) {
  protocol::MissionParseOptions options;
  options.resolve_vessel =
      protocol::default_vessel_resolver(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions");
  return protocol::parse_mission(document, options);
}

// The events of one run, in the order they happened.
struct Events {
  std::vector<nlohmann::json> list;

  void operator()(const nlohmann::json& e) { list.push_back(e); }
  int count(const std::string& kind) const {
    return static_cast<int>(std::count_if(list.begin(), list.end(), [&](const nlohmann::json& e) {
      return e.value("kind", "") == kind;
    }));
  }
  // The first event of `kind` (null when none).
  nlohmann::json first(const std::string& kind) const {
    for (const auto& e : list) {
      if (e.value("kind", "") == kind) return e;
    }
    return nullptr;
  }
  // Index of the first event of `kind`, or -1.
  int index(const std::string& kind) const {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i].value("kind", "") == kind) return static_cast<int>(i);
    }
    return -1;
  }
  std::string dump() const {
    std::string out;
    for (const auto& e : list) out += e.dump() + "\n";
    return out;
  }
};

// The medium example with a small Monte Carlo budget (the plan is what matters, not its tails):
// its routes flown in 48 worlds instead of 128.
inline nlohmann::json medium() {
  nlohmann::json m = example_mission("waverley-medium");
  m["planner"] = {{"samples", 1000}, {"scenarios", 500}, {"route_scenarios", 48}};
  return m;
}

// The mission planned as the paper's trial was (paper mode: straight legs, no turns), for the
// scenarios that replay the trial's runs, where the vehicle spends more than such a plan says and
// the supervisor's recourse is what is under test.
inline nlohmann::json paper_planned(nlohmann::json m) {
  m["planner"]["mode"] = "paper";
  return m;
}

// One in-process run (plan, agent, plant) and its events.
struct Outcome {
  mission_sim::MissionSimResult result;
  Events events;
};

inline Outcome fly(const nlohmann::json& document, mission_sim::MissionSimOptions options) {
  Outcome out;
  out.result = mission_sim::simulate_mission(parse(document), options,
                                             [&](const nlohmann::json& e) { out.events(e); });
  return out;
}

}  // namespace waverley::acceptance
