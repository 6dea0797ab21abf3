// Replan on the real energy model and solver: the planning state is rebuilt bit for bit from
// the mission alone; a replan drops what was done, starts at the reported location with the
// legs from it simulated, fits in mu_Hp - E(k), leaves other vehicles' tasks alone, takes a node
// it stands on as that node, and sends the vehicle home when no energy is left. Also the plan
// JSON fields the vehicle needs (ordered task objects, H_b, thresholds, V_lim, home).
#include "waverley/planner/replan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include "planner_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace waverley::planner {
namespace {

protocol::Mission replan_test_mission(int tasks, double budget_j, int vehicles = 1) {
  return test::spiral_mission("replan", tasks, budget_j, vehicles, /*hold_task=*/3);
}

const protocol::Task& task(const protocol::Mission& m, const std::string& id) {
  return *std::find_if(m.tasks.begin(), m.tasks.end(),
                       [&](const protocol::Task& t) { return t.id == id; });
}

// The request a vehicle sends after its first task, from a point a third of the way to the
// second, having used what the plan expected for the first leg.
ReplanRequest after_first_task(const protocol::Mission& m, const VehiclePlan& v) {
  ReplanRequest r;
  r.vehicle = v.vehicle;
  r.route = v.tasks;
  r.completed = {v.tasks.at(0)};
  const protocol::LocalPoint a = task(m, v.tasks.at(0)).position.local;
  const protocol::LocalPoint b = task(m, v.tasks.at(1)).position.local;
  r.location_local = {a.east_m + (b.east_m - a.east_m) / 3,
                      a.north_m + (b.north_m - a.north_m) / 3};
  r.energy_consumed_j = v.legs.at(0).mean_j * 1.1;
  r.replan_basis_j = v.replan_basis_j;
  return r;
}

TEST(PlanState, RebuiltFromTheMissionAloneEqualsThePlanningOne) {
  const protocol::Mission m = replan_test_mission(10, 20000.0, 2);
  const PlannedMission planned = plan_mission_with_state(m);
  ASSERT_TRUE(planned.state);
  EXPECT_EQ(planned.state->method, "top");
  const auto rebuilt = build_plan_state(m);
  ASSERT_EQ(rebuilt->groups.size(), planned.state->groups.size());
  const GroupState& a = *planned.state->groups[0];
  const GroupState& b = *rebuilt->groups[0];
  ASSERT_EQ(a.matrix.size(), b.matrix.size());
  for (int i = 0; i < a.matrix.size(); ++i) {
    for (int j = 0; j < a.matrix.size(); ++j) {
      ASSERT_EQ(a.matrix.mean(i, j), b.matrix.mean(i, j));
      ASSERT_TRUE(std::equal(a.matrix.scenario_row(i, j),
                             a.matrix.scenario_row(i, j) + a.matrix.scenarios(),
                             b.matrix.scenario_row(i, j)));
    }
  }
  EXPECT_EQ(a.problem.cost, b.problem.cost);
  EXPECT_GT(planned.state->bytes(), 0u);
}

TEST(Replan, DropsCompletedTasksStartsAtTheLocationAndFitsTheBudget) {
  const protocol::Mission m = replan_test_mission(12, 50000.0);
  PlannedMission planned = plan_mission_with_state(m);
  const VehiclePlan& before = planned.plan.vehicles[0];
  ASSERT_GE(before.tasks.size(), 3u);
  // Belief checks (the default): what is left of the operator's budget.
  EXPECT_DOUBLE_EQ(before.replan_basis_j, before.budget_j);
  const ReplanRequest r = after_first_task(m, before);
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);

  EXPECT_NEAR(out.budget_j, before.budget_j - r.energy_consumed_j, 1e-9);
  EXPECT_EQ(out.plan.budget_j, out.budget_j);
  EXPECT_FALSE(out.return_home);
  EXPECT_NE(out.status, protocol::SolveStatus::kInfeasible);
  EXPECT_TRUE(out.at_node.empty());
  EXPECT_EQ(out.row_samples, 600);  // max(scenarios, min(samples, 1000))
  const VehiclePlan& after = out.plan;
  EXPECT_EQ(std::count(after.tasks.begin(), after.tasks.end(), r.completed[0]), 0);
  ASSERT_FALSE(after.legs.empty());
  EXPECT_EQ(after.legs.front().from, "location");
  EXPECT_EQ(after.legs.back().to, "home");
  EXPECT_NEAR(after.start.local.east_m, r.location_local.east_m, 1e-6);
  EXPECT_LE(after.energy_mean_j, out.budget_j * (1 + 1e-9));  // expected-energy mode
  double legs = 0.0;
  for (const PlannedLeg& leg : after.legs) legs += leg.mean_j;
  EXPECT_NEAR(legs, after.energy_mean_j, 1e-6 * legs);
  EXPECT_EQ(after.stops.size(), after.tasks.size());
  for (std::size_t k = 0; k < after.tasks.size(); ++k) EXPECT_EQ(after.stops[k].id, after.tasks[k]);
  EXPECT_GE(out.plan.p_exceed_gaussian, 0.0);
  EXPECT_LE(out.plan.p_exceed_scenarios, 1.0);
  EXPECT_GT(out.time_limit_s, 0.0);
  EXPECT_LE(out.time_limit_s, 0.2);
  EXPECT_DOUBLE_EQ(after.replan_basis_j, before.replan_basis_j);
}

TEST(Replan, PaperLegFromAThirdOfTheWayCostsTwoThirdsOfIt) {
  // Paper legs are straight at constant speed: the rest of a leg costs its share of the length.
  // (Flight legs from a location start from rest, with a turn of unknown size.)
  protocol::Mission m = replan_test_mission(12, 25000.0);
  m.planner.mode = protocol::TrajectoryMode::kPaper;
  PlannedMission planned = plan_mission_with_state(m);
  const VehiclePlan& before = planned.plan.vehicles[0];
  ASSERT_GE(before.tasks.size(), 3u);
  const ReplanOutcome out = replan_vehicle(m, *planned.state, after_first_task(m, before));
  ASSERT_FALSE(out.plan.tasks.empty());
  ASSERT_EQ(out.plan.tasks.front(), before.tasks[1]) << "the replan keeps the next task first";
  EXPECT_EQ(out.plan.evaluation, "matrix");
  EXPECT_NEAR(out.plan.legs.front().mean_j, 2.0 / 3.0 * before.legs[1].mean_j,
              0.05 * before.legs[1].mean_j);
}

TEST(Replan, RebuiltStateGivesAReplanToo) {
  const protocol::Mission m = replan_test_mission(12, 50000.0);
  const PlannedMission planned = plan_mission_with_state(m);
  auto rebuilt = plan_state_layout(m);
  EXPECT_FALSE(rebuilt->groups[0]);  // built on demand
  const ReplanOutcome out =
      replan_vehicle(m, *rebuilt, after_first_task(m, planned.plan.vehicles[0]));
  EXPECT_TRUE(rebuilt->groups[0]);
  EXPECT_FALSE(out.plan.tasks.empty());
}

TEST(Replan, NoEnergyLeftMeansStraightHome) {
  const protocol::Mission m = replan_test_mission(12, 50000.0);
  PlannedMission planned = plan_mission_with_state(m);
  ReplanRequest r = after_first_task(m, planned.plan.vehicles[0]);
  r.energy_consumed_j = r.replan_basis_j + 1.0;
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);
  EXPECT_TRUE(out.return_home);
  EXPECT_EQ(out.status, protocol::SolveStatus::kInfeasible);
  EXPECT_EQ(out.budget_j, 0.0);
  EXPECT_TRUE(out.plan.tasks.empty());
  ASSERT_EQ(out.plan.legs.size(), 1u);
  EXPECT_EQ(out.plan.legs[0].from, "location");
  EXPECT_EQ(out.plan.legs[0].to, "home");
  EXPECT_GT(out.plan.legs[0].mean_j, 0.0);
  EXPECT_GT(out.plan.p_exceed_gaussian, 0.5);  // over a zero budget

  // Some energy left, but less than the way home: still home.
  r.energy_consumed_j = r.replan_basis_j - 1.0;
  const ReplanOutcome tight = replan_vehicle(m, *planned.state, r);
  EXPECT_TRUE(tight.return_home);
  EXPECT_EQ(tight.plan.legs.size(), 1u);
}

TEST(Replan, AtACompletedTaskUsesItsMatrixRow) {
  const protocol::Mission m = replan_test_mission(12, 50000.0);
  PlannedMission planned = plan_mission_with_state(m);
  ReplanRequest r = after_first_task(m, planned.plan.vehicles[0]);
  r.location_geo = task(m, r.completed[0]).position.geo;
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);
  EXPECT_EQ(out.at_node, r.completed[0]);
  EXPECT_EQ(out.row_samples, 0);
  ASSERT_FALSE(out.plan.legs.empty());
  EXPECT_EQ(out.plan.legs.front().from, r.completed[0]);
  // At home with nothing done: a fresh tour from home.
  ReplanRequest home = r;
  home.completed.clear();
  home.location_geo = m.home_geo;
  home.energy_consumed_j = 0.0;
  const ReplanOutcome again = replan_vehicle(m, *planned.state, home);
  EXPECT_EQ(again.at_node, "home");
  EXPECT_FALSE(again.plan.tasks.empty());
  EXPECT_EQ(again.plan.legs.front().from, "home");
}

TEST(Replan, OtherVehiclesKeepTheirTasks) {
  const protocol::Mission m = replan_test_mission(14, 30000.0, 2);
  PlannedMission planned = plan_mission_with_state(m);
  const VehiclePlan& mine = planned.plan.vehicles[0];
  const VehiclePlan& theirs = planned.plan.vehicles[1];
  ASSERT_GE(mine.tasks.size(), 2u);
  ASSERT_FALSE(theirs.tasks.empty());
  ReplanRequest r = after_first_task(m, mine);
  r.unavailable = theirs.tasks;
  r.energy_consumed_j = 0.0;  // lots left: it would take theirs if it could
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);
  for (const std::string& t : out.plan.tasks) {
    EXPECT_EQ(std::count(theirs.tasks.begin(), theirs.tasks.end(), t), 0) << t;
    EXPECT_NE(t, r.completed[0]);
  }
}

TEST(Replan, SkippedTasksAreDroppedAndUnknownIdsNameTheField) {
  const protocol::Mission m = replan_test_mission(12, 50000.0);
  PlannedMission planned = plan_mission_with_state(m);
  ReplanRequest r = after_first_task(m, planned.plan.vehicles[0]);
  r.skipped = {planned.plan.vehicles[0].tasks.at(1)};
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);
  EXPECT_EQ(std::count(out.plan.tasks.begin(), out.plan.tasks.end(), r.skipped[0]), 0);

  r.completed.push_back("nope");
  try {
    replan_vehicle(m, *planned.state, r);
    FAIL() << "unknown task accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/completed/1");
  }
  r.completed.pop_back();
  r.vehicle = "asv-9";
  EXPECT_THROW(replan_vehicle(m, *planned.state, r), Error);
}

TEST(Replan, SequentialMissionReplansOnARebuiltGroup) {
  protocol::Mission m = replan_test_mission(12, 15000.0, 2);
  m.vehicles[1].cruise_speed_mps = 0.9;  // another speed: planned one after the other
  const PlannedMission planned = plan_mission_with_state(m);
  ASSERT_EQ(planned.state->method, "sequential");
  auto rebuilt = plan_state_layout(m);
  const VehiclePlan& second = planned.plan.vehicles[1];
  if (second.tasks.size() < 2) GTEST_SKIP() << "second vehicle got fewer than two tasks";
  ReplanRequest r = after_first_task(m, second);
  r.unavailable = planned.plan.vehicles[0].tasks;
  const ReplanOutcome out = replan_vehicle(m, *rebuilt, r);
  EXPECT_FALSE(rebuilt->groups[0]);  // only the vehicle's own group is built
  EXPECT_TRUE(rebuilt->groups[1]);
  for (const std::string& t : out.plan.tasks) {
    EXPECT_EQ(std::count(r.unavailable.begin(), r.unavailable.end(), t), 0) << t;
  }
}

TEST(PlanJson, VehiclePartsCarryWhatTheSupervisorNeeds) {
  const protocol::Mission m = replan_test_mission(8, 25000.0);
  const nlohmann::json j = to_json(plan_mission(m));
  const nlohmann::json& v = j["vehicles"][0];
  ASSERT_FALSE(v["tasks"].empty());
  ASSERT_EQ(v["ordered_tasks"].size(), v["tasks"].size());
  for (std::size_t k = 0; k < v["tasks"].size(); ++k) {
    const nlohmann::json& t = v["ordered_tasks"][k];
    EXPECT_EQ(t["id"], v["tasks"][k]);
    const protocol::Task& src = task(m, t["id"]);
    EXPECT_DOUBLE_EQ(t["lat"].get<double>(), src.position.geo.lat_deg);
    EXPECT_DOUBLE_EQ(t["x_m"].get<double>(), src.position.local.east_m);
    EXPECT_DOUBLE_EQ(t["reward"].get<double>(), src.reward);
    EXPECT_EQ(t["kind"], src.kind == protocol::TaskKind::kHold ? "hold" : "waypoint");
    EXPECT_DOUBLE_EQ(t["hold_s"].get<double>(), src.kind == protocol::TaskKind::kHold ? 20.0 : 0.0);
  }
  const protocol::Battery& b = m.vehicles[0].vessel.battery;
  EXPECT_DOUBLE_EQ(v["battery"]["capacity_j"].get<double>(), b.capacity_j);
  EXPECT_DOUBLE_EQ(v["battery"]["capacity_std_j"].get<double>(), b.capacity_std_j);
  EXPECT_DOUBLE_EQ(v["battery"]["limit_voltage_v"].get<double>(), b.limit_voltage_v);
  EXPECT_DOUBLE_EQ(v["thresholds"]["delta_b"].get<double>(), m.planner.delta_b);
  EXPECT_DOUBLE_EQ(v["thresholds"]["delta_p"].get<double>(), m.planner.delta_p);
  EXPECT_DOUBLE_EQ(v["thresholds"]["delta_t"].get<double>(), m.planner.delta_t);
  EXPECT_DOUBLE_EQ(v["home"]["lat"].get<double>(), m.home_geo.lat_deg);
  EXPECT_DOUBLE_EQ(v["home"]["x_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(v["battery"]["state_of_charge"].get<double>(), m.vehicles[0].state_of_charge);
  EXPECT_EQ(v["thresholds"]["checks"], "belief");
  EXPECT_DOUBLE_EQ(v["thresholds"]["delta_r"].get<double>(), m.planner.delta_r);
  EXPECT_DOUBLE_EQ(v["replan_basis_j"].get<double>(), v["budget_j"].get<double>());
}

// The paper's rule on paper checks: a replan's energy is measured from the plan's mu_Hp.
TEST(PlanJson, PaperChecksMeasureReplansFromTheRoutesMean) {
  protocol::Mission m = replan_test_mission(8, 20000.0);
  m.planner.checks = protocol::SupervisorChecks::kPaper;
  const nlohmann::json v = to_json(plan_mission(m))["vehicles"][0];
  EXPECT_EQ(v["thresholds"]["checks"], "paper");
  EXPECT_DOUBLE_EQ(v["replan_basis_j"].get<double>(), v["energy_mean_j"].get<double>());
  EXPECT_LT(v["replan_basis_j"].get<double>(), v["budget_j"].get<double>());
}

}  // namespace
}  // namespace waverley::planner

namespace waverley::planner {
namespace {

// The one replan rule (server and in-process link): the report is checked against the plan in
// force, other vehicles' tasks (routed or done) stay theirs, measured energies accumulate, and
// the new version's plan has the vehicle's part replaced with the totals brought up to date.
TEST(ApplyReplan, ReplacesThePartAndRefreshesThePlan) {
  const protocol::Mission m = replan_test_mission(14, 30000.0, 2);
  PlannedMission planned = plan_mission_with_state(m);
  protocol::Plan plan = planned.plan;
  ASSERT_EQ(plan.vehicles.size(), 2u);
  const VehiclePlan& first = plan.vehicles[0];
  ASSERT_GE(first.tasks.size(), 2u);
  ASSERT_FALSE(plan.vehicles[1].tasks.empty());
  plan.vehicles[1].completed = {"done-by-2"};  // as a replan of vehicle 2 would have recorded

  const ReplanRequest base = after_first_task(m, first);
  protocol::ReplanRequest report;
  report.request_id = "r1";
  report.plan_version = 1;
  report.completed = base.completed;
  report.task_energies_j = {{base.completed[0], 777.0}};
  report.location_local = base.location_local;
  report.energy_consumed_j = base.energy_consumed_j;
  const PreparedReplan replan = prepare_replan(m, *planned.state, plan, 1, first.vehicle, report);
  EXPECT_EQ(replan.vehicle, 0u);
  for (const std::string& t : plan.vehicles[1].tasks) {
    EXPECT_NE(std::find(replan.request.unavailable.begin(), replan.request.unavailable.end(), t),
              replan.request.unavailable.end())
        << t;
  }
  EXPECT_NE(
      std::find(replan.request.unavailable.begin(), replan.request.unavailable.end(), "done-by-2"),
      replan.request.unavailable.end());
  EXPECT_DOUBLE_EQ(replan.request.replan_basis_j, first.replan_basis_j);

  apply_replan(m, plan, replan, 2);
  const VehiclePlan& now = plan.vehicles[0];
  EXPECT_TRUE(now.replanned);
  EXPECT_EQ(now.route_version, 2);
  EXPECT_EQ(now.completed, report.completed);
  EXPECT_EQ(now.task_energies_j.at(base.completed[0]), 777.0);
  EXPECT_EQ(now.replan_status, replan.outcome.status);
  EXPECT_DOUBLE_EQ(plan.reward, now.reward + plan.vehicles[1].reward);
  for (const std::string& t : plan.unassigned) {
    EXPECT_EQ(std::find(now.tasks.begin(), now.tasks.end(), t), now.tasks.end()) << t;
    EXPECT_NE(t, base.completed[0]);
  }

  // The version the vehicle flew is now before its route changed: stale.
  try {
    prepare_replan(m, *planned.state, plan, 2, first.vehicle, report);
    FAIL() << "a stale plan_version was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
    EXPECT_EQ(e.field(), "/plan_version");
  }
  report.plan_version = 3;  // not issued yet
  EXPECT_THROW(prepare_replan(m, *planned.state, plan, 2, first.vehicle, report), Error);
}

}  // namespace
}  // namespace waverley::planner

namespace waverley::planner {
namespace {

TEST(ReplanOptions, InvalidOptionsAreRefusedNamingTheField) {
  std::string why;
  EXPECT_TRUE(ReplanOptions{}.IsValid(&why)) << why;
  ReplanOptions o;
  o.solver_threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("solver_threads"), std::string::npos) << why;
  o = {};
  o.at_node_radius_m = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("at_node_radius_m"), std::string::npos) << why;
  const protocol::Mission m = replan_test_mission(6, 20000.0);
  ReplanRequest r;
  r.vehicle = m.vehicles[0].id;
  // Refused before anything is built or simulated.
  EXPECT_THROW(replan_vehicle(m, *plan_state_layout(m), r, o), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::planner
