// The planner tests' mission: `tasks` on a spiral about the trial datum (rewards 1-5), the
// waverley-asv preset, 3 m/s wind from the west with 1 m/s gusts, small sample counts.
#pragma once

#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cmath>
#include <string>

namespace waverley::planner::test {

// Task `hold_task` (when >= 0) is a 20 s hold.
inline protocol::Mission spiral_mission(const std::string& name, int tasks, double budget_j,
                                        int vehicles = 1, int hold_task = -1) {
  protocol::Mission m;
  m.name = name;
  m.home_geo = {-41.431043, 147.188485};
  const protocol::LocalFrame frame(m.home_geo);
  for (int k = 0; k < tasks; ++k) {
    protocol::Task t;
    t.id = "t" + std::to_string(k);
    const double a = 2.4 * k, r = 8.0 + 3.0 * k;
    t.position.local = {r * std::cos(a), r * std::sin(a)};
    t.position.geo = frame.to_latlon(t.position.local);
    t.reward = 1 + (k * 7) % 5;
    if (k == hold_task) {
      t.kind = protocol::TaskKind::kHold;
      t.hold_s = 20.0;
    }
    m.tasks.push_back(t);
  }
  const protocol::Vessel asv =
      protocol::parse_vessel(protocol::default_vessel_resolver(".")("waverley-asv"));
  for (int v = 0; v < vehicles; ++v) {
    protocol::Vehicle vehicle;
    vehicle.id = "asv-" + std::to_string(v + 1);
    vehicle.vessel = asv;
    vehicle.budget_j = budget_j;
    vehicle.start.geo = m.home_geo;
    m.vehicles.push_back(vehicle);
  }
  m.environment.wind_speed_mps = 3.0;
  m.environment.wind_from_deg = 270.0;
  m.environment.gust_mps = 1.0;
  m.planner.samples = 600;
  m.planner.scenarios = 300;
  // Each planned route flown in 48 worlds, not the product's 128: these tests check what the
  // flights decide (fits, repairs, replans), not the precision of the plan's quantiles, and the
  // flights are most of their time.
  m.planner.route_scenarios = 48;
  m.planner.threads = 2;
  // Stagnation, not the clock, ends the search: the same routes on a busy machine (a 0.5 s limit
  // cut the search short under ctest -j2 and changed a route a test compares).
  m.planner.time_limit_s = 60.0;
  return m;
}

}  // namespace waverley::planner::test
