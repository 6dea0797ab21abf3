// The world with no uncertainty left (known_world.hpp): any draw of the known vessel is the
// truth it was made from, so a planner given it plans with the truth.
#include "waverley/energy_model/known_world.hpp"
#include "test_support.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/energy_model/thruster_set.hpp"

#include <gtest/gtest.h>

namespace waverley::energy {
namespace {

void expect_same_hull(const HullModel& a, const HullModel& b) {
  const double HullModel::*members[] = {
      &HullModel::m,     &HullModel::xg,    &HullModel::iz,    &HullModel::xudot,
      &HullModel::yvdot, &HullModel::yrdot, &HullModel::nvdot, &HullModel::nrdot,
      &HullModel::xu,    &HullModel::yv,    &HullModel::yr,    &HullModel::nv,
      &HullModel::nr,    &HullModel::xuu,   &HullModel::yvv,   &HullModel::nrr};
  for (auto member : members) EXPECT_DOUBLE_EQ(a.*member, b.*member);
}

TEST(KnownWorld, EveryDrawOfTheKnownVesselIsTheTruth) {
  const protocol::Vessel vessel = test::load_preset("waverley-asv");
  const protocol::Environment env;
  const SampleModel truth = make_sample_model(vessel, env, draw_scenario(7, 3));
  ASSERT_NE(truth.power_scale, 1.0);  // a draw that moved the power curves
  const protocol::Vessel known = known_vessel(vessel, truth);
  for (std::uint64_t k : {0u, 1u, 99u}) {
    const SampleModel again = make_sample_model(known, env, draw_scenario(11, k));
    expect_same_hull(again.hull, truth.hull);
    EXPECT_DOUBLE_EQ(again.hotel_w, truth.hotel_w);
    // The power scale moved into the curves: the same electrical power for the same thrust.
    QpVector thrust(static_cast<Eigen::Index>(vessel.thrusters.size()));
    thrust.setConstant(12.0);
    const ThrusterSet real(vessel, AllocationMode::kAutopilot);
    const ThrusterSet model(known, AllocationMode::kAutopilot);
    EXPECT_NEAR(model.electrical_power_w(thrust, again.power_scale),
                real.electrical_power_w(thrust, truth.power_scale), 1e-9);
  }
  EXPECT_EQ(known.battery.capacity_std_j, 0.0);
  EXPECT_TRUE(known.uncertainty.identified.empty());
}

TEST(KnownWorld, AKnownEnvironmentHasNoForecastError) {
  protocol::Environment forecast;
  forecast.wind_speed_mps = 4.0;
  forecast.gust_mps = 1.5;
  const protocol::Environment known = known_environment(forecast);
  for (std::uint64_t k : {0u, 5u}) {
    const protocol::Environment drawn = drawn_environment(known, draw_scenario(3, k));
    EXPECT_DOUBLE_EQ(drawn.wind_speed_mps, 4.0);
    EXPECT_DOUBLE_EQ(drawn.wind_from_deg, forecast.wind_from_deg);
    EXPECT_DOUBLE_EQ(drawn.current_speed_mps, forecast.current_speed_mps);
  }
  EXPECT_DOUBLE_EQ(known.gust_mps, 1.5);  // gusts are weather, not a forecast error
  // The forecast itself does move between draws (the test above could not pass by accident).
  EXPECT_NE(drawn_environment(forecast, draw_scenario(3, 0)).wind_speed_mps, 4.0);
}

}  // namespace
}  // namespace waverley::energy
