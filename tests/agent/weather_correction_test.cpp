// The measured weather's correction: nothing while the wind is within the worlds' spread or not
// yet measured long enough; outside it, the legs into the measured wind cost more and those with
// it less, the way home from here too, and a completed leg is measured against its whole.
#include "waverley/agent/weather_correction.hpp"
#include "agent_test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::agent {
namespace {

// 16 worlds of a 3 m/s westerly (the air moves east), a little spread.
protocol::RouteWorlds westerly_worlds() {
  protocol::RouteWorlds w;
  for (int i = 0; i < 16; ++i) {
    w.index.push_back(i);
    w.wind_east_mps.push_back(3.0 + 0.05 * (i % 4));
    w.wind_north_mps.push_back(0.05 * (i / 4));
  }
  return w;
}

struct Fixture {
  protocol::Vessel vessel = test::preset("waverley-asv");
  Pilot pilot{vessel};
  protocol::RouteWorlds worlds = westerly_worlds();
  // Home, 40 m north, back home: the first leg north, the second south.
  WeatherCorrectionInput input(double t_s, Eigen::Vector2d wind, double seconds) const {
    WeatherCorrectionInput in;
    in.t_s = t_s;
    in.worlds = &worlds;
    in.stops = {{0.0, 0.0}, {0.0, 40.0}, {0.0, 0.0}};
    in.leg = 0;
    in.eta = {0.0, 0.0, M_PI / 2.0};
    in.pilot = &pilot;
    in.wind = protocol::MeasuredWind{wind.x(), wind.y(), 1.0, seconds};
    return in;
  }
};

TEST(WeatherCorrection, NothingWithinTheWorldsOrBeforeTheWindIsKnown) {
  const Fixture f;
  WeatherCorrection c(f.vessel);
  c.update(f.input(0.0, {0.0, 7.0}, 10.0));  // a southerly, but measured for 10 s only
  EXPECT_FALSE(c.ready());
  EXPECT_TRUE(c.leg_extra_j().empty());
  c.update(f.input(1.0, {3.3, 0.2}, 90.0));  // the forecast's westerly
  EXPECT_TRUE(c.ready());
  EXPECT_TRUE(c.leg_extra_j().empty());
  EXPECT_EQ(c.home_extra_j(), 0.0);
}

TEST(WeatherCorrection, TheMeasuredSoutherlyCostsOnTheLegIntoItAndSavesOnTheOneWithIt) {
  const Fixture f;
  WeatherCorrection c(f.vessel);
  // A 7 m/s northerly (the air moves south): the leg north is into it, the leg home with it.
  c.update(f.input(0.0, {0.0, -7.0}, 90.0));
  ASSERT_EQ(c.leg_extra_j().size(), 2u);
  ASSERT_EQ(c.whole_leg_extra_j().size(), 2u);
  EXPECT_GT(c.whole_leg_extra_j()[0], 300.0);
  EXPECT_LT(c.whole_leg_extra_j()[1], c.whole_leg_extra_j()[0]);
  // At home, the way home is nothing either way.
  EXPECT_NEAR(c.home_extra_j(), 0.0, 1e-9);
  // Not again within its period; then again, from further up the leg.
  WeatherCorrectionInput later = f.input(5.0, {0.0, -7.0}, 95.0);
  later.eta = {0.0, 30.0, M_PI / 2.0};
  c.update(later);
  EXPECT_NEAR(c.home_extra_j(), 0.0, 1e-9);
  later.t_s = WeatherCorrection::kPeriodS + 1.0;
  c.update(later);
  EXPECT_LT(c.home_extra_j(), 0.0);                         // home from 30 m up is with the wind
  EXPECT_LT(c.leg_extra_j()[0], c.whole_leg_extra_j()[0]);  // the rest of the leg only
}

}  // namespace
}  // namespace waverley::agent
