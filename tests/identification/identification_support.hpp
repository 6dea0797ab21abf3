// Simulated logs with a known true vessel, for the identification tests: the trial ASV as the
// prior, a "true" ASV that differs from it the way a real hull and thrusters might (damping
// +25 %, power curves +15 %, hotel +3 W), missions flown with the onboard agent against the
// simulated plant (mission_sim, draw_true_model off so that the plant is that true vessel) and
// written by the agent's own AgentLog.
#pragma once

#include "../support/temp_dir.hpp"
#include "waverley/energy_model/identification.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace waverley::identification_test {

inline protocol::Vessel preset(const std::string& name) {
  return protocol::parse_vessel(protocol::default_vessel_resolver(".")(name));
}

inline protocol::Vessel true_asv() {
  protocol::Vessel v = preset("waverley-asv");
  protocol::Hull& h = v.hull;
  for (double* d : {&h.x_u, &h.y_v, &h.y_r, &h.n_v, &h.n_r, &h.x_uu, &h.y_vv, &h.n_rr}) {
    *d *= 1.25;
  }
  for (protocol::Thruster& t : v.thrusters) {
    t.power.k_forward *= 1.15;
    t.power.k_reverse *= 1.15;
  }
  v.hotel.mean_w += 3.0;
  v.name = "true-asv";
  return v;
}

inline nlohmann::json example_mission(const std::string& name) {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/" + name + ".geojson");
  return nlohmann::json::parse(in);
}

// An example mission in calm water for one vehicle of `vessel` with budget enough for every
// task, planned in realistic mode with a small Monte Carlo.
inline protocol::Mission calm_mission(const std::string& name, const protocol::Vessel& vessel,
                                      double cruise_speed_mps = 0.7, double budget_j = 250000.0,
                                      const std::string& mode = "realistic") {
  nlohmann::json m = example_mission(name);
  // The agent flies the vessel file's set-point (the mission's cruise_speed_mps is the
  // planner's), so both are set.
  protocol::Vessel flown = vessel;
  flown.control.cruise_speed_mps = cruise_speed_mps;
  m["environment"] = nlohmann::json::object();
  m["planner"] = {{"samples", 400}, {"scenarios", 200}, {"mode", mode}};
  m["vehicles"] = {{{"id", "asv-1"},
                    {"vessel", protocol::to_json(flown)},
                    {"budget_j", budget_j},
                    {"cruise_speed_mps", cruise_speed_mps}}};
  return protocol::parse_mission(m, {});
}

// A survey line in calm water: `count` waypoints `spacing_m` apart from home along `bearing`
// (degrees from east, counter-clockwise), visited in order, so that every task is a straight
// cruise through its waypoint; then home. Planned in paper mode, whose straight constant-speed
// legs are what the vessel flies here (the example missions' short legs are mostly turns on
// the spot, which neither trajectory mode prices like the autopilot flies them).
inline protocol::Mission survey_line(const protocol::Vessel& vessel, int count, double spacing_m,
                                     double bearing_deg) {
  nlohmann::json tasks = nlohmann::json::array();
  const double a = bearing_deg * 3.14159265358979323846 / 180.0;
  for (int k = 1; k <= count; ++k) {
    tasks.push_back(
        {{"id", "s" + std::to_string(k)},
         {"position",
          {{"east_m", k * spacing_m * std::cos(a)}, {"north_m", k * spacing_m * std::sin(a)}}},
         {"reward", 1}});
  }
  const nlohmann::json m = {
      {"version", 1},
      {"name", "survey-line"},
      {"home", {{"lat", -41.431043}, {"lon", 147.188485}}},
      {"ordered", true},
      {"vehicles",
       {{{"id", "asv-1"}, {"vessel", protocol::to_json(vessel)}, {"budget_j", 250000.0}}}},
      {"tasks", tasks},
      {"planner", {{"samples", 400}, {"scenarios", 200}, {"mode", "paper"}}}};
  return protocol::parse_mission(m, {});
}

// Flies the mission's plan on the plant `truth` (the plan and the agent know only the mission's
// vessel), without recourse so that every planned task is flown; logs in `log_dir`.
inline mission_sim::MissionSimResult fly(const protocol::Mission& mission, std::uint64_t seed,
                                         const std::string& log_dir, double noise_scale = 1.0) {
  mission_sim::MissionSimOptions o;
  o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
  o.agent.shore_range_m = 0.0;
  o.plant.seed = seed;
  o.plant.draw_true_model = false;
  o.plant.sensors.noise_scale = noise_scale;
  o.log_dir = log_dir;
  return mission_sim::simulate_mission(mission, o);
}

}  // namespace waverley::identification_test
