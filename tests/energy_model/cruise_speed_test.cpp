// Energy-optimal cruise speed: the NLopt answer is a true minimum of the energy per metre.
#include "waverley/energy_model/cruise_speed.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::energy {
namespace {

class CruiseSpeedTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CruiseSpeedTest, OptimumIsATrueMinimum) {
  const protocol::Vessel v = test::load_preset(GetParam());
  const CruiseSpeed best = optimal_cruise_speed(v);
  const double u = best.speed_mps;
  ASSERT_GT(u, v.control.min_speed_mps);
  ASSERT_LT(u, v.control.max_speed_mps);
  EXPECT_FALSE(best.at_bound);
  const double j = cruise_energy_per_m(v, u);
  EXPECT_NEAR(best.energy_per_m_j, j, 1e-9 * j);
  EXPECT_NEAR(best.energy_per_m_j, (best.propulsion_w + best.hotel_w) / u, 1e-9 * j);
  EXPECT_EQ(best.hotel_w, v.hotel.mean_w);
  EXPECT_GE(cruise_energy_per_m(v, 0.95 * u), j);
  EXPECT_GE(cruise_energy_per_m(v, 1.05 * u), j);
  // No point of a fine scan over the allowed range is lower (beyond the optimiser tolerance).
  const double lo = v.control.min_speed_mps, hi = v.control.max_speed_mps;
  for (int k = 0; k <= 400; ++k) {
    const double s = lo + (hi - lo) * k / 400.0;
    EXPECT_GE(cruise_energy_per_m(v, s), j * (1.0 - 1e-7)) << "speed " << s;
  }
  // The balance at the optimum: d/dU [(P(U) + H) / U] = 0, i.e. P'(U) U = P(U) + H.
  const double h = 1e-4;
  const double dp =
      (cruise_energy_per_m(v, u + h) * (u + h) - cruise_energy_per_m(v, u - h) * (u - h)) /
      (2.0 * h);
  EXPECT_NEAR(dp * u, best.propulsion_w + best.hotel_w, 1e-2 * (best.propulsion_w + best.hotel_w));
}

INSTANTIATE_TEST_SUITE_P(Presets, CruiseSpeedTest, ::testing::Values("waverley-asv", "otter"),
                         test::preset_test_name);

// The trial ASV sailed at 0.7 m/s; with a 23.8 W hotel load and the T200 curve its most
// economical speed is lower but of the same order (a few tenths of a metre per second).
TEST(CruiseSpeed, AsvOptimumIsPlausible) {
  const CruiseSpeed best = optimal_cruise_speed(test::load_preset("waverley-asv"));
  EXPECT_GT(best.speed_mps, 0.25);
  EXPECT_LT(best.speed_mps, 0.7);
  EXPECT_GT(best.energy_per_m_j, 50.0);
  EXPECT_LT(best.energy_per_m_j, 300.0);
  // Sailing at the trial's 0.7 m/s costs more per metre.
  EXPECT_GT(cruise_energy_per_m(test::load_preset("waverley-asv"), 0.7), best.energy_per_m_j);
}

TEST(CruiseSpeed, BoundsAreHonoured) {
  const protocol::Vessel v = test::load_preset("waverley-asv");
  CruiseSpeedOptions o;
  o.min_speed_mps = 0.6;
  o.max_speed_mps = 1.0;
  const CruiseSpeed best = optimal_cruise_speed(v, o);
  EXPECT_NEAR(best.speed_mps, 0.6, 1e-3);
  EXPECT_TRUE(best.at_bound);
  o.min_speed_mps = 1.0;
  o.max_speed_mps = 0.5;
  EXPECT_THROW(optimal_cruise_speed(v, o), std::exception);
}

}  // namespace
}  // namespace waverley::energy
