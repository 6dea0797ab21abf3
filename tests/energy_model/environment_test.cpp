// Wind and current loads: direction conventions, headwind legs cost more than downwind legs,
// and the gust quadrature is exact for polynomials of the wind speed.
#include "waverley/energy_model/environment.hpp"
#include "test_support.hpp"
#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/scenario.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace waverley::energy {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Environment, CompassConventions) {
  EXPECT_NEAR(compass_to_enu(0.0), kPi / 2.0, 1e-15);     // north
  EXPECT_NEAR(compass_to_enu(90.0), 0.0, 1e-15);          // east
  EXPECT_NEAR(enu_to_compass(-kPi / 2.0), 180.0, 1e-12);  // south
  EXPECT_NEAR(enu_to_compass(kPi), 270.0, 1e-12);         // west
  protocol::Environment e;
  e.wind_speed_mps = 4.0;
  e.wind_from_deg = 0.0;  // a northerly blows towards the south
  e.current_speed_mps = 0.5;
  e.current_to_deg = 90.0;  // flows east
  const EnvironmentState s = EnvironmentState::nominal(e);
  EXPECT_NEAR(s.wind_east, 0.0, 1e-12);
  EXPECT_NEAR(s.wind_north, -4.0, 1e-12);
  EXPECT_NEAR(s.current_east, 0.5, 1e-12);
  EXPECT_NEAR(s.current_north, 0.0, 1e-12);
}

TEST(Environment, WindPushesDownwindAndTurnsTheBowIntoIt) {
  const protocol::Hull hull = test::load_preset("waverley-asv").hull;
  EnvironmentState env;
  env.wind_east = 5.0;  // blowing towards the east
  // Heading east, at rest: a tailwind pushes forward only.
  const Vector3 tail = wind_load(hull, env, 0.0, Vector3::Zero());
  EXPECT_GT(tail[0], 0.0);
  EXPECT_NEAR(tail[1], 0.0, 1e-12);
  EXPECT_NEAR(tail[2], 0.0, 1e-12);
  // Heading north: the wind comes from the west = the port side; it pushes to starboard (-y).
  const Vector3 beam = wind_load(hull, env, kPi / 2.0, Vector3::Zero());
  EXPECT_LT(beam[1], 0.0);
  // Heading west-north-west into this westerly, the wind comes over the port bow.
  const Vector3 bow_port = wind_load(hull, env, kPi - 0.5, Vector3::Zero());
  EXPECT_GT(bow_port[2], 0.0) << "wind on the port bow must turn the bow to port, into it";
  // Quadratic in the relative speed.
  env.wind_east = 10.0;
  EXPECT_NEAR(wind_load(hull, env, 0.0, Vector3::Zero())[0], 4.0 * tail[0], 1e-12);
  // Moving at the wind's speed there is no relative wind.
  EXPECT_LT(wind_load(hull, env, 0.0, Vector3(10.0, 0.0, 0.0)).norm(), 1e-12);
}

TEST(Environment, GustQuadratureIsExactForPolynomials) {
  GustNode nodes[3];
  const double v = 6.0, s = 1.5;
  ASSERT_EQ(gust_quadrature(v, s, nodes), 3);
  auto mean_of = [&](auto f) {
    double m = 0.0;
    for (const GustNode& n : nodes) m += n.weight * f(n.speed);
    return m;
  };
  EXPECT_NEAR(mean_of([](double /*x*/) { return 1.0; }), 1.0, 1e-15);
  EXPECT_NEAR(mean_of([](double x) { return x; }), v, 1e-12);
  // E[(V + g)^2] = V^2 + s^2: the mean of a quadratic wind load over gusts.
  EXPECT_NEAR(mean_of([](double x) { return x * x; }), v * v + s * s, 1e-12);
  EXPECT_NEAR(mean_of([&](double x) { return std::pow(x - v, 4); }), 3.0 * std::pow(s, 4), 1e-10);
  EXPECT_NEAR(mean_of([&](double x) { return std::pow(x - v, 5); }), 0.0, 1e-10);
  // No gusts: the mean speed alone.
  ASSERT_EQ(gust_quadrature(v, 0.0, nodes), 1);
  EXPECT_EQ(nodes[0].speed, v);
  EXPECT_EQ(nodes[0].weight, 1.0);
}

// The same leg speed with the wind ahead and astern: into the wind costs more, so the energy
// matrix is asymmetric (E_ij != E_ji).
class HeadwindLeg : public ::testing::TestWithParam<std::string> {};

TEST_P(HeadwindLeg, IntoTheWindCostsMoreThanDownwind) {
  const protocol::Vessel v = test::load_preset(GetParam());
  const LegEnergyModel model(v);
  protocol::Environment e;
  e.wind_speed_mps = 5.0;
  e.wind_from_deg = 0.0;  // from the north
  e.gust_mps = 1.0;
  const SampleModel windy = nominal_sample_model(v, e);
  const SampleModel calm = nominal_sample_model(v, protocol::Environment{});
  ReferenceState north, south;
  north.nu = south.nu = {v.control.cruise_speed_mps, 0.0, 0.0};
  north.psi = kPi / 2.0;   // heading north = into the wind
  south.psi = -kPi / 2.0;  // downwind
  const double p_head = model.power(windy, north).propulsion_w;
  const double p_tail = model.power(windy, south).propulsion_w;
  const double p_calm = model.power(calm, north).propulsion_w;
  EXPECT_GT(p_head, p_calm);
  EXPECT_LT(p_tail, p_calm);
  EXPECT_GT(p_head, 1.05 * p_tail);
  // Hotel load is the same either way.
  EXPECT_EQ(model.power(windy, north).hotel_w, model.power(windy, south).hotel_w);
  // And a head current costs more than a following one (current flowing south).
  protocol::Environment c;
  c.current_speed_mps = 0.2;
  c.current_to_deg = 180.0;
  const SampleModel current = nominal_sample_model(v, c);
  EXPECT_GT(model.power(current, north).propulsion_w, model.power(current, south).propulsion_w);
}

// Without wind or current, heading does not matter.
TEST_P(HeadwindLeg, CalmWaterIsHeadingInvariant) {
  const protocol::Vessel v = test::load_preset(GetParam());
  const LegEnergyModel model(v);
  const SampleModel calm = nominal_sample_model(v, protocol::Environment{});
  ReferenceState s;
  s.nu = {v.control.cruise_speed_mps, 0.0, 0.0};
  const double p0 = model.power(calm, s).total_w();
  for (double psi : {0.5, 2.0, -1.0, kPi}) {
    s.psi = psi;
    EXPECT_NEAR(model.power(calm, s).total_w(), p0, 1e-12 * p0);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, HeadwindLeg, ::testing::Values("waverley-asv", "otter"),
                         test::preset_test_name);

}  // namespace
}  // namespace waverley::energy
