// The onboard belief of the remaining route's energy: it starts as the plan's worlds, learns
// which worlds the flight is in from completed legs, the current leg and the anemometer, widens
// and scales (not collapses) when every world is wrong, and forgets a world flown again in other
// weather.
#include "waverley/agent/mission_belief.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace waverley::agent {
namespace {

constexpr int kWorlds = 64;

// Three legs (start -> A -> B -> home); world i's legs cost (1 + 0.01 i) x 1000, 2000 and
// 1500 J: a draggy hull or a strong wind makes every leg dearer together. Home from A is 1400 J,
// from B the leg home itself; the wind grows with the world, east from 0 to 6.3 m/s.
BeliefRoute route() {
  BeliefRoute r;
  BeliefLeg a, b, home;
  for (int i = 0; i < kWorlds; ++i) {
    const double f = 1.0 + 0.01 * i;
    r.worlds.push_back(i);
    r.wind.emplace_back(0.1 * i, 0.0);
    a.energy_j.push_back(1000.0 * f);
    a.home_j.push_back(0.0);  // the start is home
    b.energy_j.push_back(2000.0 * f);
    b.home_j.push_back(1400.0 * f);
    home.energy_j.push_back(1500.0 * f);
    home.home_j.push_back(1500.0 * f);
  }
  r.legs = {a, b, home};
  return r;
}

double world_mean_route() {
  double sum = 0.0;
  for (int i = 0; i < kWorlds; ++i) sum += 4500.0 * (1.0 + 0.01 * i);
  return sum / kWorlds;
}

BeliefQuery at_start(double usable_j = 1e6) {
  BeliefQuery q;
  q.usable_j = usable_j;
  q.usable_std_j = 0.0;
  return q;
}

TEST(MissionBelief, StartsAsThePlansWorlds) {
  MissionBelief b;
  b.set_route(route());
  const BeliefSummary s = b.evaluate(at_start());
  // The worlds' mean route, widened a little by the chance that they missed the weather.
  EXPECT_NEAR(s.remaining_mean_j, world_mean_route(), 0.02 * world_mean_route());
  EXPECT_GT(s.remaining_mean_j, world_mean_route());
  EXPECT_LT(s.remaining_p05_j, 4500.0 * 1.03);
  EXPECT_GT(s.remaining_p95_j, 4500.0 * 1.6);
  EXPECT_NEAR(s.ess, kWorlds, 1e-6);
  EXPECT_NEAR(s.p_outside, BeliefOptions{}.outside_prior, 1e-9);
  EXPECT_DOUBLE_EQ(s.home_mean_j, 0.0);  // at home
  EXPECT_EQ(s.p_fit, 1.0);
}

TEST(MissionBelief, LearnsWhichWorldTheFlightIsIn) {
  MissionBelief b;
  b.set_route(route());
  // The first leg cost what world 40 says.
  b.leg_completed(0, 1000.0 * 1.40);
  BeliefQuery q = at_start();
  q.leg = 1;
  const BeliefSummary s = b.evaluate(q);
  const double world40_rest = 3500.0 * 1.40;
  EXPECT_NEAR(s.remaining_mean_j, world40_rest, 0.05 * world40_rest);
  // Narrower than the plan's band of the rest, but not collapsed onto one world.
  MissionBelief fresh;
  fresh.set_route(route());
  const BeliefSummary unlearned = fresh.evaluate(q);
  EXPECT_LT(s.remaining_p95_j - s.remaining_p05_j,
            0.8 * (unlearned.remaining_p95_j - unlearned.remaining_p05_j));
  EXPECT_GE(s.ess, BeliefOptions{}.min_ess - 1e-6);
  EXPECT_LT(s.ess, 0.75 * kWorlds);
  EXPECT_LT(s.p_outside, 0.1);
  // The replan request says so: world 40 weighs more than world 0.
  const protocol::VehicleBelief r = b.report(q);
  EXPECT_GT(r.worlds.at(40).weight, 5.0 * r.worlds.at(0).weight);
  EXPECT_NEAR(r.energy_scale, 1.0, 0.05);
}

TEST(MissionBelief, WeatherOutsideEveryWorldScalesAndWidensInsteadOfCollapsing) {
  MissionBelief b;
  b.set_route(route());
  // Both legs cost 1.9x the dearest world's.
  b.leg_completed(0, 1000.0 * 1.63 * 1.9);
  b.leg_completed(1, 2000.0 * 1.63 * 1.9);
  BeliefQuery q = at_start();
  q.leg = 2;
  const BeliefSummary s = b.evaluate(q);
  EXPECT_GT(s.p_outside, 0.99);
  EXPECT_GE(s.ess, BeliefOptions{}.min_ess - 1e-6);
  EXPECT_GT(s.scale_mean, 1.6);
  // The leg home, learned: about 1.9 x the dearest world's, which the worlds alone never reach.
  const double learned = 1500.0 * 1.63 * 1.9;
  EXPECT_NEAR(s.remaining_mean_j, learned, 0.1 * learned);
  EXPECT_GT(s.remaining_p95_j, learned);
  EXPECT_LT(s.remaining_p05_j, learned);
  const protocol::VehicleBelief r = b.report(q);
  EXPECT_GT(r.energy_scale, 1.6);
  EXPECT_GT(r.energy_scale_std, 0.0);
}

TEST(MissionBelief, TheAnemometerWeighsTheWorldsByTheirWind) {
  MissionBelief b;
  b.set_route(route());
  b.observe_wind({5.0, 0.0});  // world 50's wind
  const BeliefSummary s = b.evaluate(at_start());
  const double world50 = 4500.0 * 1.5;
  EXPECT_NEAR(s.remaining_mean_j, world50, 0.06 * world50);
  EXPECT_LT(s.ess, kWorlds / 2.0);
}

TEST(MissionBelief, TheCurrentLegCostsAtLeastWhatItHasCostSoFar) {
  MissionBelief b;
  b.set_route(route());
  BeliefQuery q = at_start();
  q.leg_fraction = 0.6;
  q.leg_energy_j = 1500.0;  // beyond every world's whole first leg (1000-1630 J)
  const BeliefSummary s = b.evaluate(q);
  // Cheap worlds are ruled out, and every leg to come is dearer than they said.
  EXPECT_GT(s.remaining_mean_j, 3500.0 * 1.45);
  EXPECT_GT(s.scale_mean, 1.0);
  BeliefQuery early = q;
  early.leg_energy_j = 300.0;  // well within every world's leg: no news
  const BeliefSummary calm = b.evaluate(early);
  EXPECT_NEAR(calm.ess, kWorlds, 1e-6);
}

TEST(MissionBelief, SafeReturnWeighsTheEnergyHomeFromHereAgainstTheUsableEnergy) {
  MissionBelief b;
  b.set_route(route());
  b.leg_completed(0, 1000.0 * 1.2);
  BeliefQuery q = at_start(5000.0);
  q.leg = 1;
  q.leg_fraction = 0.5;  // half way from A to B: home halfway between A's and B's
  q.usable_std_j = 100.0;
  const std::vector<double> home = b.home_from_here(q);
  EXPECT_NEAR(home[20], 0.5 * 1.2 * (1400.0 + 1500.0), 1e-9);
  EXPECT_GT(b.evaluate(q).p_home, 0.999);
  q.usable_j = 1800.0;  // about the energy home: a coin toss
  const double p = b.evaluate(q).p_home;
  EXPECT_GT(p, 0.1);
  EXPECT_LT(p, 0.9);
  q.usable_j = 1000.0;
  EXPECT_LT(b.evaluate(q).p_home, 0.01);
}

TEST(MissionBelief, GoingHomeEarlierFitsWhereTheWholeRouteDoesNot) {
  MissionBelief b;
  b.set_route(route());
  // On the first leg, 4,400 J left: the route (4,500 to 7,300 J) does not fit; going home after
  // A (1,000 + 1,400 J, x 1 to 1.63: at most 3,900 J) does.
  BeliefQuery q = at_start(4400.0);
  q.usable_std_j = 50.0;
  EXPECT_LT(b.evaluate(q).p_fit, 0.1);
  EXPECT_GT(b.p_fit_home_after(q, 1), 0.95);
  EXPECT_LT(b.p_fit_home_after(q, 2), 0.1);  // home after B: the whole route
  q.usable_j = 2000.0;
  EXPECT_LT(b.p_fit_home_after(q, 1), 0.2);
}

TEST(MissionBelief, AWorldFlownInOtherWeatherIsForgotten) {
  MissionBelief b;
  b.set_route(route());
  b.leg_completed(0, 1000.0 * 1.40);
  BeliefQuery q = at_start();
  q.leg = 1;
  ASSERT_LT(b.evaluate(q).ess, 0.75 * kWorlds);
  // The same route and worlds: what was learned stays.
  b.set_route(route());
  EXPECT_LT(b.evaluate(q).ess, 0.75 * kWorlds);
  // A replan in the wind the vehicle measured: every world's weather is new.
  BeliefRoute moved = route();
  for (Eigen::Vector2d& w : moved.wind) w.y() += 2.0;
  b.set_route(moved);
  EXPECT_NEAR(b.evaluate(q).ess, kWorlds, 1e-6);
}

TEST(MissionBelief, AGaussianPlanLearnsTheOverrun) {
  // One world of the legs' means, each with its own 10 % spread.
  BeliefRoute r;
  r.worlds = {-1};
  r.legs = {
      {{1000.0}, {0.0}, 0.1, {}}, {{2000.0}, {1400.0}, 0.1, {}}, {{1500.0}, {1500.0}, 0.1, {}}};
  MissionBelief b;
  b.set_route(r);
  BeliefQuery q = at_start();
  EXPECT_NEAR(b.evaluate(q).remaining_mean_j, 4500.0, 0.05 * 4500.0);
  b.leg_completed(0, 1500.0);
  b.leg_completed(1, 3000.0);
  q.leg = 2;
  const BeliefSummary s = b.evaluate(q);
  EXPECT_GT(s.scale_mean, 1.3);
  EXPECT_NEAR(s.remaining_mean_j, 1500.0 * 1.5, 0.15 * 2250.0);
  EXPECT_TRUE(b.report(q).worlds.empty());  // the one world names none
}

TEST(MissionBelief, InconsistentRoutesAndOptionsAreRefused) {
  MissionBelief b;
  BeliefRoute r = route();
  r.legs[1].home_j.pop_back();
  EXPECT_THROW(b.set_route(r), std::invalid_argument);
  r = route();
  r.legs[2].energy_j[5] = std::nan("");
  EXPECT_THROW(b.set_route(r), std::invalid_argument);
  r = route();
  r.wind.pop_back();
  EXPECT_THROW(b.set_route(r), std::invalid_argument);
  BeliefOptions o;
  o.outside_prior = 1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("outside_prior"), std::string::npos);
}

}  // namespace
}  // namespace waverley::agent
