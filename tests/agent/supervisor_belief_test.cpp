// The supervisor's belief checks: the point of safe return, the plan check against the usable
// energy and the budget, the shortened route out of the shore's range, the belief in every
// decision, and a plan whose worlds do not fit its route refused.
#include "supervisor_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace waverley::agent {
namespace {

constexpr int kWorlds = 32;

// The test plan (start -> T1 -> T2 -> T3 -> home, 1000 / 2000 / 1500 / 1200 J) with worlds:
// world i costs (0.9 + 0.2 i / kWorlds) x each leg; home from T1 700 J, from T2 1100 J, from T3
// the leg home.
SupervisorPlan plan_with_worlds() {
  SupervisorPlan p = test::plan();
  const double legs[] = {1000.0, 2000.0, 1500.0, 1200.0};
  const double home[] = {0.0, 700.0, 1100.0, 1200.0};
  protocol::RouteWorlds& w = p.worlds;
  w.leg_j.resize(4);
  w.leg_s.resize(4);
  w.home_j.resize(4);
  for (int i = 0; i < kWorlds; ++i) {
    const double f = 0.9 + 0.2 * i / kWorlds;
    w.index.push_back(i);
    w.wind_east_mps.push_back(3.0);
    w.wind_north_mps.push_back(0.0);
    for (int k = 0; k < 4; ++k) {
      w.leg_j[k].push_back(f * legs[k]);
      w.leg_s[k].push_back(f * legs[k] / 100.0);
      w.home_j[k].push_back(f * home[k]);
    }
  }
  p.budget_j = 6500.0;
  return p;
}

SupervisorOptions belief_options() {
  SupervisorOptions o = test::options();
  o.checks = protocol::SupervisorChecks::kBelief;
  o.delta_t = -1.0;
  return o;
}

// On the first leg, a third of the way, with `usable_j` left in the battery.
SupervisorInput on_first_leg(double usable_j) {
  SupervisorInput in = test::healthy();
  in.battery_energy_j = in.plan_energy_j = in.task_energy_j = 300.0;
  in.distance_remaining_m = 40.0;
  in.trajectory_length_m = 60.0;
  in.usable_j = usable_j;
  in.usable_std_j = 100.0;
  return in;
}

TEST(SupervisorBelief, ContinuesWhenTheRouteFitsAndReportsTheBelief) {
  Supervisor s(plan_with_worlds(), belief_options());
  const SupervisorDecision d = s.tick(on_first_leg(20000.0));
  EXPECT_EQ(d.recourse, Recourse::kContinue);
  ASSERT_TRUE(d.belief.has_value());
  EXPECT_GT(d.belief->remaining_mean_j, 5000.0);
  EXPECT_LT(d.belief->remaining_mean_j, 6500.0);
  EXPECT_LE(d.belief->remaining_p05_j, d.belief->remaining_mean_j);
  EXPECT_GE(d.belief->remaining_p95_j, d.belief->remaining_mean_j);
  EXPECT_DOUBLE_EQ(d.s_b, d.belief->p_home);  // safe return stands for S_b
  EXPECT_DOUBLE_EQ(d.s_p, d.belief->p_fit);
  EXPECT_GT(d.s_p, 0.999);
  ASSERT_TRUE(s.belief_report().has_value());
  EXPECT_EQ(s.belief_report()->worlds.size(), static_cast<std::size_t>(kWorlds));
}

TEST(SupervisorBelief, SafeReturnWhenTheEnergyHomeNoLongerFitsTheUsableEnergy) {
  Supervisor s(plan_with_worlds(), belief_options());
  // Home from a third of the way to T1 is about 230 J: 200 J left is not enough.
  const SupervisorDecision d = s.tick(on_first_leg(200.0));
  EXPECT_EQ(d.recourse, Recourse::kReturnHome);
  EXPECT_EQ(d.return_reason, ReturnReason::kSafeReturn);
  EXPECT_LT(d.s_b, 0.99);
  EXPECT_EQ(s.mode(), SupervisorMode::kReturningHome);
  // On the way home the belief is the leg home from where the vehicle turned.
  SupervisorInput home = on_first_leg(200.0);
  home.distance_remaining_m = 20.0;
  home.trajectory_length_m = 20.0;
  const SupervisorDecision next = s.tick(home);
  ASSERT_TRUE(next.belief.has_value());
  EXPECT_LT(next.belief->remaining_mean_j, 400.0);
  EXPECT_EQ(next.recourse, Recourse::kContinue);
}

TEST(SupervisorBelief, ReplansWhenTheRouteMayNotFitOrBreaksTheBudget) {
  {
    Supervisor s(plan_with_worlds(), belief_options());
    // 5,000 J usable: the rest of the route (about 5,400 J) may not fit, home easily does.
    const SupervisorDecision d = s.tick(on_first_leg(5000.0));
    EXPECT_EQ(d.recourse, Recourse::kReplan);
    EXPECT_EQ(d.replan_reason, ReplanReason::kUsable);
    EXPECT_LT(d.s_p, 0.85);
    EXPECT_EQ(s.mode(), SupervisorMode::kHoldingForReplan);
  }
  {
    SupervisorPlan p = plan_with_worlds();
    p.budget_j = 5000.0;  // less than the route is expected to take
    Supervisor s(std::move(p), belief_options());
    // Asked at a task boundary (en route only the battery is urgent).
    SupervisorInput in = on_first_leg(20000.0);
    EXPECT_EQ(s.tick(in).recourse, Recourse::kContinue);
    s.leg_completed(1000.0);
    in.task_energy_j = 0.0;
    in.plan_energy_j = in.battery_energy_j = 1000.0;
    in.time_s += 1.0;
    const SupervisorDecision d = s.tick(in);
    EXPECT_EQ(d.recourse, Recourse::kReplan);
    EXPECT_EQ(d.replan_reason, ReplanReason::kBudget);
  }
  {
    SupervisorOptions o = belief_options();
    o.delta_p = -1.0;  // both plan checks off
    SupervisorPlan p = plan_with_worlds();
    p.budget_j = 5000.0;
    Supervisor s(std::move(p), o);
    EXPECT_EQ(s.tick(on_first_leg(5000.0)).recourse, Recourse::kContinue);
  }
}

TEST(SupervisorBelief, OutOfRangeTheRouteIsShortenedToWhatStillFits) {
  Supervisor s(plan_with_worlds(), belief_options());
  // 3,500 J: T1 then home (about 1,000 + 700 J) and T1, T2 then home (about 4,000 J)...
  const SupervisorDecision d = s.tick(on_first_leg(3500.0));
  ASSERT_EQ(d.recourse, Recourse::kReplan);
  const Supervisor::ShortenedRoute cut = s.shorten_route();
  // ... keep T1 only.
  EXPECT_EQ(cut.dropped, (std::vector<std::string>{"T2", "T3"}));
  EXPECT_GE(cut.p_fit, 0.85);
  EXPECT_EQ(s.mode(), SupervisorMode::kFollowingPlan);
  ASSERT_EQ(s.plan().tasks.size(), 1u);
  EXPECT_EQ(s.plan().tasks[0].id, "T1");
  EXPECT_NEAR(s.plan().home_leg.mean_j, 700.0, 0.01 * 700.0);  // home from T1
  // The shortened route fits: no new recourse.
  EXPECT_EQ(s.tick(on_first_leg(3500.0)).recourse, Recourse::kContinue);
  // With too little for any task, nothing is kept: the caller goes home.
  Supervisor poor(plan_with_worlds(), belief_options());
  ASSERT_EQ(poor.tick(on_first_leg(1200.0)).recourse, Recourse::kReplan);
  EXPECT_TRUE(poor.shorten_route().dropped.empty());
}

TEST(SupervisorBelief, LegsLearnedCarryIntoTheNextLegsBelief) {
  Supervisor s(plan_with_worlds(), belief_options());
  SupervisorInput in = on_first_leg(20000.0);
  const double before = s.tick(in).belief->remaining_mean_j;
  s.leg_completed(1000.0 * 1.6);  // far dearer than every world
  in.task_energy_j = 0.0;
  in.plan_energy_j = in.battery_energy_j = 1600.0;
  in.time_s += 1.0;
  const SupervisorDecision d = s.tick(in);
  ASSERT_TRUE(d.belief.has_value());
  EXPECT_GT(d.belief->scale_mean, 1.3);
  EXPECT_GT(d.belief->remaining_mean_j, 1.3 * (before - 1000.0));
}

TEST(SupervisorBelief, APlanWhoseWorldsDoNotMatchItsRouteIsRefused) {
  SupervisorPlan p = plan_with_worlds();
  p.worlds.leg_j.pop_back();
  EXPECT_THROW(Supervisor(p, belief_options()), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::agent
