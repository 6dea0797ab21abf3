// The vehicle's physics flown home: it arrives, costs what a calm cruise costs in calm water,
// more into the wind and less with it; the ratio the belief takes is the weather's.
#include "waverley/agent/home_flight.hpp"
#include "agent_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::agent {
namespace {

TEST(HomeFlight, CostsMoreIntoTheWindThanWithIt) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const HomeFlight flight(vessel);
  const Pilot pilot(vessel);
  // 40 m north of home, facing home (south), at rest.
  const Eigen::Vector3d eta(0.0, 40.0, -M_PI / 2.0);
  const Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  const Eigen::Vector2d home(0.0, 0.0);
  const double calm = flight.energy_j(pilot, eta, rest, home, {0.0, 0.0}, 0.0);
  // About the cruise: (40 - 2.5 m radius) / 0.7 m/s at hotel plus propulsion (100-200 W).
  ASSERT_TRUE(std::isfinite(calm));
  EXPECT_GT(calm, 37.5 / 0.7 * 100.0);
  EXPECT_LT(calm, 37.5 / 0.7 * 250.0);
  // A 7 m/s southerly (the air moves north): into it on the way home, and with it.
  const double into = flight.energy_j(pilot, eta, rest, home, {0.0, 7.0}, 2.5);
  const double with = flight.energy_j(pilot, eta, rest, home, {0.0, -7.0}, 2.5);
  ASSERT_TRUE(std::isfinite(into));
  ASSERT_TRUE(std::isfinite(with));
  EXPECT_GT(into, 1.1 * calm);
  EXPECT_LT(with, calm);
}

}  // namespace
}  // namespace waverley::agent
