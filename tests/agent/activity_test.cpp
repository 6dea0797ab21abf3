// The one state machine of what the vehicle does: the activity derives from the supervisor's mode
// and the agent's phase, so the two cannot disagree, through pause, go-to, replan and return home.
#include "waverley/agent/activity.hpp"
#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace waverley::agent {
namespace {

constexpr SupervisorMode kAllModes[] = {
    SupervisorMode::kFollowingPlan, SupervisorMode::kHoldingForReplan,
    SupervisorMode::kReturningHome, SupervisorMode::kEmergency, SupervisorMode::kDone};
constexpr Phase kAllPhases[] = {Phase::kStarting, Phase::kOnLeg, Phase::kAtHoldTask, Phase::kPaused,
                                Phase::kGoto};

// Whether an activity is possible in the supervisor's mode (paused and go-to: the operator's, on
// the plan or on the way home).
bool activity_agrees_with(Activity a, SupervisorMode m) {
  switch (a) {
    case Activity::kStarting:
    case Activity::kTransit:
    case Activity::kHoldingTask:
      return m == SupervisorMode::kFollowingPlan;
    case Activity::kHoldingForReplan:
      return m == SupervisorMode::kHoldingForReplan;
    case Activity::kReturningHome:
      return m == SupervisorMode::kReturningHome;
    case Activity::kPaused:
    case Activity::kGoto:
      return m == SupervisorMode::kFollowingPlan || m == SupervisorMode::kReturningHome;
    case Activity::kDone:
      return m == SupervisorMode::kDone;
    case Activity::kEmergency:
      return m == SupervisorMode::kEmergency;
  }
  return false;
}

TEST(Activity, NoPhaseContradictsTheSupervisorsMode) {
  for (SupervisorMode m : kAllModes) {
    for (Phase p : kAllPhases) {
      if (p == Phase::kStarting && m != SupervisorMode::kFollowingPlan) continue;  // unreachable
      const Activity a = activity_of(m, p);
      EXPECT_TRUE(activity_agrees_with(a, m)) << to_string(a) << " in " << to_string(m);
    }
  }
}

TEST(Activity, WireNamesAreUnchanged) {
  // In the enum's order: telemetry "mode" and the log's mode column.
  const std::vector<std::string> names = {
      "starting", "transit", "holding_task", "holding_for_replan", "returning_home",
      "paused",   "goto",    "done",         "emergency"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(to_string(static_cast<Activity>(i)), names[i]);
  }
}

// A mission's course with a real supervisor: every step's activity agrees with its mode.
TEST(Activity, FollowsTheSupervisorThroughPauseGotoReplanAndReturnHome) {
  Supervisor s(test::plan(), test::options());
  Phase phase = Phase::kStarting;
  const auto now = [&] { return activity_of(s.mode(), phase); };
  EXPECT_EQ(now(), Activity::kStarting);
  phase = Phase::kOnLeg;
  EXPECT_EQ(now(), Activity::kTransit);

  // Pause, then a go-to: the operator's, while the supervisor still follows the plan.
  s.set_operator_hold(true);
  phase = Phase::kPaused;
  EXPECT_EQ(now(), Activity::kPaused);
  phase = Phase::kGoto;
  EXPECT_EQ(now(), Activity::kGoto);
  s.set_operator_hold(false);
  phase = Phase::kOnLeg;
  EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);

  // The plan check fires: holding for the replan whatever the phase says.
  SupervisorInput overrun = test::healthy();
  overrun.plan_energy_j = 6000.0;
  ASSERT_EQ(s.tick(overrun).recourse, Recourse::kReplan);
  EXPECT_EQ(now(), Activity::kHoldingForReplan);
  phase = Phase::kAtHoldTask;
  EXPECT_EQ(now(), Activity::kHoldingForReplan);

  // The replan fails: the supervisor returns home, and so does the activity.
  s.replan_failed();
  phase = Phase::kOnLeg;
  EXPECT_EQ(now(), Activity::kReturningHome);
  // Paused on the way home, then resumed: the leg is still the leg home.
  phase = Phase::kPaused;
  EXPECT_EQ(now(), Activity::kPaused);
  phase = Phase::kOnLeg;
  EXPECT_EQ(now(), Activity::kReturningHome);
  s.leg_completed(1000.0);
  EXPECT_EQ(now(), Activity::kDone);
}

TEST(Activity, TheOperatorsReturnHomeAndTheBatteryEndAHold) {
  Supervisor s(test::plan(), test::options());
  EXPECT_EQ(activity_of(s.mode(), Phase::kAtHoldTask), Activity::kHoldingTask);
  s.return_home();
  EXPECT_EQ(activity_of(s.mode(), Phase::kAtHoldTask), Activity::kReturningHome);

  Supervisor low(test::plan(), test::options());
  SupervisorInput in = test::healthy();
  in.battery_energy_j = 302400.0;  // S_b = 0.5 < delta_b = 0.6
  ASSERT_EQ(low.tick(in).recourse, Recourse::kReturnHome);
  EXPECT_EQ(activity_of(low.mode(), Phase::kOnLeg), Activity::kReturningHome);
  in.voltage_v = 9.0;
  ASSERT_EQ(low.tick(in).recourse, Recourse::kEmergency);
  for (Phase p : kAllPhases) EXPECT_EQ(activity_of(low.mode(), p), Activity::kEmergency);
}

TEST(Activity, MovingAndStationKeepingAreDisjoint) {
  for (SupervisorMode m : kAllModes) {
    for (Phase p : kAllPhases) {
      const Activity a = activity_of(m, p);
      EXPECT_FALSE(is_moving(a) && is_station_keeping(a)) << to_string(a);
    }
  }
  EXPECT_TRUE(is_moving(Activity::kGoto));
  EXPECT_TRUE(is_station_keeping(Activity::kHoldingForReplan));
  EXPECT_FALSE(is_station_keeping(Activity::kDone));
  EXPECT_FALSE(is_moving(Activity::kStarting));
}

}  // namespace
}  // namespace waverley::agent
