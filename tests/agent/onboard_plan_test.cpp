// The vehicle's reading of the server's plan document (protocol/plan.hpp): fields,
// hold tasks, the leg count, errors naming the field, and the supervisor's view of the plan.
#include "waverley/agent/onboard_plan.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace waverley::agent {
namespace {

// Two tasks (T2 a 30 s hold), so three legs: start -> T1 -> T2 -> home.
nlohmann::json plan_document() {
  return nlohmann::json::parse(R"({
    "mission": "m-42",
    "plan_version": 3,
    "status": "planned",
    "method": "exact",
    "vehicle": {
      "id": "asv-1",
      "budget_j": 250000.0,
      "tasks": ["T1", "T2"],
      "reward": 7.0,
      "ordered_tasks": [
        {"id": "T1", "lat": 51.5001, "lon": -0.1001, "x_m": 12.5, "y_m": -7.0, "reward": 2.0,
         "kind": "waypoint", "hold_s": 0},
        {"id": "T2", "lat": 51.5003, "lon": -0.1003, "x_m": -20.0, "y_m": 33.0, "reward": 5.0,
         "kind": "hold", "hold_s": 30}
      ],
      "legs": [
        {"from": "start", "to": "T1", "mean_j": 1000.0, "std_j": 100.0},
        {"from": "T1", "to": "T2", "mean_j": 2500.0, "std_j": 150.0},
        {"from": "T2", "to": "home", "mean_j": 1200.0, "std_j": 90.0}
      ],
      "start": {"lat": 51.5, "lon": -0.1, "x_m": 1.0, "y_m": 2.0},
      "home": {"lat": 51.5, "lon": -0.1, "x_m": 0.0, "y_m": 0.0},
      "energy_mean_j": 4700.0,
      "energy_std_j": 205.0,
      "replan_basis_j": 4800.0,
      "battery": {"capacity_j": 302400.0, "capacity_std_j": 275.0, "limit_voltage_v": 10.2},
      "thresholds": {"delta_b": 0.6, "delta_p": 0.85, "delta_t": -1}
    }
  })");
}

// The field an invalid document is rejected for.
std::string rejected_field(const nlohmann::json& document) {
  try {
    parse_onboard_plan(document);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField) << e.what();
    return e.field();
  }
  ADD_FAILURE() << "accepted: " << document.dump();
  return "";
}

TEST(OnboardPlan, ReadsEveryFieldOfThePlanDocument) {
  const OnboardPlan p = parse_onboard_plan(plan_document());
  EXPECT_EQ(p.mission, "m-42");
  EXPECT_EQ(p.plan_version, 3);
  EXPECT_EQ(p.vehicle, "asv-1");
  ASSERT_EQ(p.tasks.size(), 2u);
  EXPECT_EQ(p.tasks[0].id, "T1");
  EXPECT_DOUBLE_EQ(p.tasks[0].position_m.x(), 12.5);
  EXPECT_DOUBLE_EQ(p.tasks[0].position_m.y(), -7.0);
  EXPECT_DOUBLE_EQ(p.tasks[0].reward, 2.0);
  EXPECT_EQ(p.tasks[1].id, "T2");
  EXPECT_DOUBLE_EQ(p.tasks[1].position_m.x(), -20.0);
  EXPECT_DOUBLE_EQ(p.tasks[1].position_m.y(), 33.0);
  ASSERT_EQ(p.legs.size(), 3u);
  EXPECT_DOUBLE_EQ(p.legs[1].mean_j, 2500.0);
  EXPECT_DOUBLE_EQ(p.legs[1].std_j, 150.0);
  EXPECT_DOUBLE_EQ(p.start_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(p.start_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(p.home_m.x(), 0.0);
  EXPECT_DOUBLE_EQ(p.home_m.y(), 0.0);
  EXPECT_DOUBLE_EQ(p.home_geo.lat_deg, 51.5);
  EXPECT_DOUBLE_EQ(p.home_geo.lon_deg, -0.1);
  EXPECT_DOUBLE_EQ(p.energy_mean_j, 4700.0);
  EXPECT_DOUBLE_EQ(p.energy_std_j, 205.0);
  EXPECT_DOUBLE_EQ(p.replan_basis_j, 4800.0);
  EXPECT_DOUBLE_EQ(p.battery_capacity_j, 302400.0);
  EXPECT_DOUBLE_EQ(p.battery_capacity_std_j, 275.0);
  EXPECT_DOUBLE_EQ(p.limit_voltage_v, 10.2);
  EXPECT_DOUBLE_EQ(p.delta_b, 0.6);
  EXPECT_DOUBLE_EQ(p.delta_p, 0.85);
  EXPECT_DOUBLE_EQ(p.delta_t, -1.0);
  EXPECT_FALSE(p.return_home);
  EXPECT_DOUBLE_EQ(p.reward(), 7.0);
}

TEST(OnboardPlan, HoldTasksCarryTheirHoldTime) {
  const OnboardPlan p = parse_onboard_plan(plan_document());
  EXPECT_FALSE(p.tasks[0].hold);
  EXPECT_DOUBLE_EQ(p.tasks[0].hold_s, 0.0);
  EXPECT_TRUE(p.tasks[1].hold);
  EXPECT_DOUBLE_EQ(p.tasks[1].hold_s, 30.0);
}

TEST(OnboardPlan, OptionalFieldsTakeTheirDefaults) {
  nlohmann::json d = plan_document();
  d["vehicle"].erase("replan_basis_j");
  d["vehicle"]["battery"].erase("limit_voltage_v");
  d["vehicle"]["ordered_tasks"][1].erase("hold_s");
  // return_home is a replan answer's field: read only in a replanned part (replan_status).
  d["vehicle"]["replan_status"] = "infeasible";
  d["vehicle"]["return_home"] = true;
  const OnboardPlan p = parse_onboard_plan(d);
  EXPECT_DOUBLE_EQ(p.replan_basis_j, 4700.0);  // the plan's mean
  EXPECT_DOUBLE_EQ(p.limit_voltage_v, 0.0);
  EXPECT_DOUBLE_EQ(p.tasks[1].hold_s, 0.0);
  EXPECT_TRUE(p.return_home);
}

TEST(OnboardPlan, HomeOnlyPlanHasOneLeg) {
  nlohmann::json d = plan_document();
  d["vehicle"]["ordered_tasks"] = nlohmann::json::array();
  d["vehicle"]["tasks"] = nlohmann::json::array();
  d["vehicle"]["legs"] = {{{"from", "start"}, {"to", "home"}, {"mean_j", 300.0}, {"std_j", 20.0}}};
  // return_home is a replan answer's field: read only in a replanned part (replan_status).
  d["vehicle"]["replan_status"] = "infeasible";
  d["vehicle"]["return_home"] = true;
  const OnboardPlan p = parse_onboard_plan(d);
  EXPECT_TRUE(p.tasks.empty());
  ASSERT_EQ(p.legs.size(), 1u);
  const SupervisorPlan s = to_supervisor_plan(p);
  EXPECT_TRUE(s.tasks.empty());
  EXPECT_DOUBLE_EQ(s.home_leg.mean_j, 300.0);
  EXPECT_DOUBLE_EQ(s.home_leg.std_j, 20.0);
}

TEST(OnboardPlan, LegCountMismatchNamesTheLegs) {
  nlohmann::json d = plan_document();
  d["vehicle"]["legs"].erase(2);
  try {
    parse_onboard_plan(d);
    FAIL() << "two legs for two tasks accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField);
    EXPECT_EQ(e.field(), "/vehicle/legs");
    EXPECT_NE(e.message().find("expected 3 legs"), std::string::npos) << e.message();
  }
  d = plan_document();
  d["vehicle"]["legs"].push_back(d["vehicle"]["legs"][0]);
  EXPECT_EQ(rejected_field(d), "/vehicle/legs");
}

TEST(OnboardPlan, InvalidValuesNameTheirFieldPath) {
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["ordered_tasks"][1]["reward"] = -1.0;
    EXPECT_EQ(rejected_field(d), "/vehicle/ordered_tasks/1/reward");
  }
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["legs"][0]["std_j"] = -5.0;
    EXPECT_EQ(rejected_field(d), "/vehicle/legs/0/std_j");
  }
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["battery"]["capacity_j"] = 0.0;
    EXPECT_EQ(rejected_field(d), "/vehicle/battery/capacity_j");
  }
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["thresholds"]["delta_p"] = 1.5;
    EXPECT_EQ(rejected_field(d), "/vehicle/thresholds/delta_p");
  }
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["home"]["lat"] = 95.0;
    EXPECT_EQ(rejected_field(d), "/vehicle/home/lat");
  }
  {
    nlohmann::json d = plan_document();
    d["plan_version"] = 0;
    EXPECT_EQ(rejected_field(d), "/plan_version");
  }
  {
    nlohmann::json d = plan_document();
    d["vehicle"]["ordered_tasks"][0]["x_m"] = "east";
    EXPECT_EQ(rejected_field(d), "/vehicle/ordered_tasks/0/x_m");
  }
}

TEST(OnboardPlan, MissingFieldIsAnError) {
  nlohmann::json d = plan_document();
  d["vehicle"].erase("thresholds");
  EXPECT_THROW(parse_onboard_plan(d), Error);
  EXPECT_THROW(parse_onboard_plan(nlohmann::json::array()), Error);
}

TEST(OnboardPlan, SupervisorPlanTakesTheLegIntoEachTaskAndTheBattery) {
  const SupervisorPlan s = to_supervisor_plan(parse_onboard_plan(plan_document()));
  ASSERT_EQ(s.tasks.size(), 2u);
  EXPECT_EQ(s.tasks[0].id, "T1");
  EXPECT_DOUBLE_EQ(s.tasks[0].reward, 2.0);
  EXPECT_DOUBLE_EQ(s.tasks[0].leg.mean_j, 1000.0);
  EXPECT_DOUBLE_EQ(s.tasks[0].leg.std_j, 100.0);
  EXPECT_EQ(s.tasks[1].id, "T2");
  EXPECT_DOUBLE_EQ(s.tasks[1].reward, 5.0);
  EXPECT_DOUBLE_EQ(s.tasks[1].leg.mean_j, 2500.0);
  EXPECT_DOUBLE_EQ(s.tasks[1].leg.std_j, 150.0);
  EXPECT_DOUBLE_EQ(s.home_leg.mean_j, 1200.0);
  EXPECT_DOUBLE_EQ(s.home_leg.std_j, 90.0);
  EXPECT_DOUBLE_EQ(s.battery.mean, 302400.0);
  EXPECT_DOUBLE_EQ(s.battery.std, 275.0);
  std::string error;
  EXPECT_TRUE(s.IsValid(&error)) << error;
}

TEST(OnboardPlan, LaunchPoseIsAtTheStartFacingTheFirstTask) {
  const OnboardPlan plan = parse_onboard_plan(plan_document());
  const Eigen::Vector3d pose = launch_pose(plan);
  EXPECT_DOUBLE_EQ(pose.x(), 1.0);
  EXPECT_DOUBLE_EQ(pose.y(), 2.0);
  EXPECT_NEAR(pose.z(), std::atan2(-7.0 - 2.0, 12.5 - 1.0), 1e-12);
  OnboardPlan home_only = plan;
  home_only.tasks.clear();
  EXPECT_NEAR(launch_pose(home_only).z(), std::atan2(-2.0, -1.0), 1e-12);  // towards home
}

}  // namespace
}  // namespace waverley::agent
