// Acceptance scenarios (a), (c), (e), (f) of issue 5 in one process: the mission is planned,
// then flown by the onboard agent against the simulated plant (a drawn "true" vessel, sensor
// noise, gusts), replans answered by the planner in process. Scenarios with a link in them are
// in server_scenarios_test.cpp.
#include "acceptance_support.hpp"
#include "waverley/mission_sim/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace waverley::acceptance {
namespace {

using mission_sim::MissionSimOptions;
using mission_sim::MissionSimResult;

TEST(Acceptance, A_CalmWaterAmpleBatteryEveryTaskAndOnlyAsksForMore) {
  nlohmann::json m = medium();
  m["environment"] = nlohmann::json::object();  // calm, and the plant gets the same
  m["vehicles"][0]["budget_j"] = 120000;
  // Realistic trajectories: the planner prices the turns the autopilot makes at each task.
  m["planner"]["mode"] = "realistic";
  MissionSimOptions o;
  o.plant.seed = 3;
  const Outcome run = fly(m, o);
  const auto& planned = run.result.plan.vehicles.at(0).tasks;
  ASSERT_GE(planned.size(), 8u);
  // Every planned task is done; the only replans are asks for more, with energy to spare.
  const auto& done = run.result.summary.tasks_completed;
  for (const std::string& task : planned) {
    EXPECT_NE(std::find(done.begin(), done.end(), task), done.end()) << task << run.events.dump();
  }
  EXPECT_TRUE(run.result.summary.returned_home);
  EXPECT_FALSE(run.result.summary.stranded);
  for (const char* recourse : {"task_skipped", "return_home", "emergency", "stopped"}) {
    EXPECT_EQ(run.events.count(recourse), 0) << recourse << "\n" << run.events.dump();
  }
  for (const auto& e : run.events.list) {
    if (e["kind"] == "replan_requested") {
      EXPECT_EQ(e["reason"], "spare") << e;
    }
  }
  EXPECT_EQ(run.events.count("task_done"), static_cast<int>(done.size()));
  // What it used is within the plan's spread of what it expected (the turns are priced).
  EXPECT_LT(run.result.summary.energy_used_j, run.result.plan.vehicles[0].energy_mean_j * 1.1);
}

TEST(Acceptance, C_LikeRun22TaskSkipsAndStillHome) {
  // delta_t = 0.5, delta_p off; gusty wind the planner did not know about.
  MissionSimOptions o;
  o.agent.delta_t = 0.5;
  o.agent.delta_p = -1.0;
  o.weather_from_mission = false;
  o.plant.weather.wind_speed_mps = 6.0;
  o.plant.weather.wind_from_deg = 250.0;
  o.plant.weather.gust_std_mps = 2.0;
  const Outcome run = fly(medium(), o);
  EXPECT_GE(run.result.summary.tasks_skipped.size(), 1u) << run.events.dump();
  EXPECT_EQ(run.events.count("task_skipped"),
            static_cast<int>(run.result.summary.tasks_skipped.size()));
  for (const auto& e : run.events.list) {
    if (e["kind"] == "task_skipped") {
      EXPECT_LT(e["s_t"].get<double>(), 0.5) << e;
    }
  }
  EXPECT_EQ(run.events.count("replan_requested"), 0);
  EXPECT_TRUE(run.result.summary.returned_home) << run.events.dump();
  EXPECT_FALSE(run.result.summary.stranded);
}

TEST(Acceptance, E_BatterySurvivalBelowDeltaBReturnsHome) {
  // The paper's checks: the vessel's usable capacity H_b is small (the battery keeps a reserve
  // the supervisor does not count on); only the battery check is on.
  nlohmann::json m = paper_planned(medium());
  m["planner"]["checks"] = "paper";
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/vessels/waverley-asv.json");
  nlohmann::json vessel = nlohmann::json::parse(in);
  vessel["battery"]["capacity_j"] = 30000;
  m["vehicles"][0]["vessel"] = vessel;
  m["vehicles"][0]["budget_j"] = 29000;
  MissionSimOptions o;
  o.agent.delta_b = 0.5;
  o.agent.delta_p = -1.0;
  o.agent.delta_t = -1.0;
  o.plant_battery_capacity_j = 120000;
  o.weather_from_mission = false;
  o.plant.weather.wind_speed_mps = 5.0;
  o.plant.weather.wind_from_deg = 250.0;
  o.plant.weather.gust_std_mps = 1.5;
  const Outcome run = fly(m, o);
  const nlohmann::json home = run.events.first("return_home");
  ASSERT_FALSE(home.is_null()) << run.events.dump();
  EXPECT_EQ(home["reason"], "battery");
  EXPECT_LT(home["s_b"].get<double>(), 0.5);
  EXPECT_TRUE(run.result.summary.returned_home) << run.events.dump();
  // Left before the plan was done, with energy beyond H_b's mean used.
  EXPECT_LT(run.result.summary.tasks_completed.size(), run.result.plan.vehicles[0].tasks.size());
  EXPECT_GT(run.result.summary.energy_used_j, 30000.0);
}

TEST(Acceptance, F_VoltageBelowLimitIsEmergencyPowerSave) {
  // A battery started nearly flat: its voltage collapses on the mission.
  MissionSimOptions o;
  o.plant.battery.initial_state_of_charge = 0.03;
  o.plant.battery.draw_capacity = false;
  const Outcome run = fly(medium(), o);
  const nlohmann::json emergency = run.events.first("emergency");
  ASSERT_FALSE(emergency.is_null()) << run.events.dump();
  EXPECT_LT(emergency["voltage_v"].get<double>(), 10.2);
  EXPECT_TRUE(run.result.summary.stranded);
  EXPECT_FALSE(run.result.summary.returned_home);
  EXPECT_EQ(run.events.count("home"), 0);
  // Latched: nothing happens after it.
  EXPECT_EQ(run.events.list.back()["kind"], "emergency");
}

}  // namespace
}  // namespace waverley::acceptance
