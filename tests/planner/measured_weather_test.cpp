// A replan in the wind the vehicle measured: used only when measured long enough and outside the
// forecast; the legs re-priced in it (into the wind dearer than with it), and the replan's route
// chosen on those prices and flown in that wind.
#include "measured_weather.hpp"

#include "waverley/planner/replan.hpp"

#include "planner_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::planner {
namespace {

// 8 m/s from the north (the air moves south), measured over `seconds`.
VehicleBelief northerly_gale(double seconds) {
  VehicleBelief b;
  b.wind = protocol::MeasuredWind{0.0, -8.0, 1.5, seconds};
  return b;
}

TEST(Replan, MeasuredWindIsUsedWhenLongEnoughAndOutsideTheForecast) {
  const protocol::Mission m = test::spiral_mission("measured", 4, 20000.0);
  EXPECT_FALSE(detail::replan_weather(m.environment, std::nullopt));
  EXPECT_FALSE(detail::replan_weather(m.environment, northerly_gale(10.0)));  // too short
  const auto w = detail::replan_weather(m.environment, northerly_gale(120.0));
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->wind_speed_mps, 8.0, 1e-9);
  EXPECT_NEAR(w->wind_from_deg, 0.0, 1e-9);
  // The forecast's own mean wind (3 m/s from the west) is no news.
  VehicleBelief as_forecast;
  as_forecast.wind = protocol::MeasuredWind{3.0, 0.0, 1.0, 120.0};
  EXPECT_FALSE(detail::replan_weather(m.environment, as_forecast));
}

TEST(Replan, InAMeasuredWindTheLegsArePricedIntoItDearer) {
  const protocol::Mission m = test::spiral_mission("measured", 8, 20000.0);
  const PlannedMission planned = plan_mission_with_state(m);
  const GroupState& g = *planned.state->groups[0];
  const protocol::Environment gale = *detail::replan_weather(m.environment, northerly_gale(120.0));
  const detail::RepricedLegs r =
      detail::reprice_legs(m.vehicles[0].vessel, g, m.environment, gale, {}, {});
  const auto n = g.nodes.size();
  int compared = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = i * n + j;
      ASSERT_DOUBLE_EQ(r.problem.cost[k], g.problem.cost[k] * r.factor[k]);
      ASSERT_TRUE(r.problem.scenarios);
      EXPECT_NEAR(r.problem.scenarios->Mean(static_cast<int>(i), static_cast<int>(j)),
                  g.problem.scenarios->Mean(static_cast<int>(i), static_cast<int>(j)) * r.factor[k],
                  1e-6 * (1.0 + r.problem.cost[k]));
      const double north = g.nodes[j].position.north_m - g.nodes[i].position.north_m;
      const double east = g.nodes[j].position.east_m - g.nodes[i].position.east_m;
      // A leg mostly northward (into the gale) against its way back (with it).
      if (north > 10.0 && std::abs(east) < 0.5 * north) {
        EXPECT_GT(r.factor[k], r.factor[j * n + i]) << i << " -> " << j;
        EXPECT_GT(r.factor[k], 1.0) << i << " -> " << j;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(Replan, InAMeasuredWindTheRouteIsFlownInItAndFits) {
  const protocol::Mission m = test::spiral_mission("measured", 10, 30000.0);
  PlannedMission planned = plan_mission_with_state(m);
  const VehiclePlan& before = planned.plan.vehicles[0];
  ASSERT_GE(before.tasks.size(), 2u);
  ReplanRequest r;
  r.vehicle = before.vehicle;
  r.route = before.tasks;
  r.location_local = {0.0, 0.0};
  r.energy_consumed_j = 0.0;
  r.replan_basis_j = before.replan_basis_j;
  r.belief = northerly_gale(120.0);
  const ReplanOutcome out = replan_vehicle(m, *planned.state, r);
  const VehiclePlan& v = out.plan;
  ASSERT_FALSE(v.tasks.empty());
  EXPECT_LE(v.energy_mean_j, out.budget_j);
  EXPECT_LE(v.p_run_out, m.planner.risk.run_out_alpha);
  // Its worlds blew from the north (the forecast's from the west).
  ASSERT_GT(v.worlds.size(), 0u);
  double east = 0.0, north = 0.0;
  for (std::size_t i = 0; i < v.worlds.size(); ++i) {
    east += v.worlds.wind_east_mps[i] / static_cast<double>(v.worlds.size());
    north += v.worlds.wind_north_mps[i] / static_cast<double>(v.worlds.size());
  }
  EXPECT_NEAR(north, -8.0, 1.0);
  EXPECT_NEAR(east, 0.0, 1.5);
  // A gale costs more: the same budget carries less reward than in the forecast.
  EXPECT_LE(v.reward, before.reward);
}

}  // namespace
}  // namespace waverley::planner
