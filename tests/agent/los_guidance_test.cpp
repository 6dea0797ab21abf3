#include "waverley/agent/los_guidance.hpp"
#include "waverley/agent/angles.hpp"

#include "agent_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace waverley::agent {
namespace {

TEST(WrapAngle, HalfOpenIntervalMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.1 + 4.0 * kPi), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.1 - 6.0 * kPi), -0.1, 1e-12);
  for (double a = -20.0; a <= 20.0; a += 0.173) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-9);
  }
}

TEST(LosOptions, ValidityAndVesselDefaults) {
  std::string why;
  EXPECT_TRUE(LosOptions{}.IsValid(&why)) << why;
  LosOptions bad;
  bad.acceptance_radius_m = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("acceptance_radius_m"), std::string::npos);
  bad = {};
  bad.law = LosLaw::kLookAhead;
  bad.lookahead_m = -1.0;
  EXPECT_FALSE(bad.IsValid(&why));

  const LosOptions asv = LosOptions::FromVessel(test::preset("waverley-asv"));
  EXPECT_DOUBLE_EQ(asv.cruise_speed_mps, 0.7);
  EXPECT_DOUBLE_EQ(asv.acceptance_radius_m, 2.5);
  EXPECT_NEAR(asv.heading_gate_rad, kPi / 5.0, 1e-12);
}

// Heading just north of west, waypoint just south of west: psi_d - psi is about -2 pi + 0.2
// unwrapped; wrapped it is a small left turn and the vessel keeps its cruise speed.
TEST(LosGuidance, HeadingErrorWrapsAcrossPlusMinusPi) {
  LosGuidance los;
  los.set_target({0.0, 0.0}, {-10.0, -1.0});
  const double psi = kPi - 0.1;
  const LosOutput out = los.update({0.0, 0.0}, psi, 0.7);
  const double psi_d = std::atan2(-1.0, -10.0);  // -pi + 0.0997
  EXPECT_NEAR(out.psi_d, psi_d, 1e-12);
  EXPECT_NEAR(out.psi_e, psi_d + 2.0 * kPi - psi, 1e-12);  // = 0.1997
  EXPECT_NEAR(out.psi_e, 0.1997, 1e-3);
  EXPECT_DOUBLE_EQ(out.u_d, 0.7);
  EXPECT_NEAR(out.u_e, 0.0, 1e-12);
  EXPECT_NEAR(out.distance_m, std::sqrt(101.0), 1e-12);

  // The mirror case: heading just south of west, waypoint just north: a small right turn.
  LosGuidance other;
  other.set_target({0.0, 0.0}, {-10.0, 1.0});
  const LosOutput right = other.update({0.0, 0.0}, -kPi + 0.1, 0.7);
  EXPECT_NEAR(right.psi_e, -0.1997, 1e-3);
  EXPECT_DOUBLE_EQ(right.u_d, 0.7);
}

TEST(LosGuidance, SpeedGateAtPiOverFive) {
  LosGuidance los;
  los.set_target({0.0, 0.0}, {100.0, 0.0});
  const double gate = kPi / 5.0;
  EXPECT_DOUBLE_EQ(los.update({0.0, 0.0}, gate - 1e-3, 0.5).u_d, 0.7);  // psi_e = -gate + 1e-3
  EXPECT_DOUBLE_EQ(los.update({0.0, 0.0}, gate + 1e-3, 0.5).u_d, 0.0);
  EXPECT_DOUBLE_EQ(los.update({0.0, 0.0}, -gate - 1e-3, 0.5).u_d, 0.0);
  const LosOutput behind = los.update({0.0, 0.0}, kPi, 0.5);
  EXPECT_DOUBLE_EQ(behind.u_d, 0.0);
  EXPECT_DOUBLE_EQ(behind.u_e, -0.5);
  EXPECT_NEAR(std::abs(behind.psi_e), kPi, 1e-12);
}

TEST(LosGuidance, SwitchesWaypointsInsideTheAcceptanceRadius) {
  LosGuidance los;  // r_a = 2.5 m
  los.set_path({0.0, 0.0}, {{10.0, 0.0}, {10.0, 10.0}});
  LosOutput out = los.update({7.4, 0.0}, 0.0, 0.7);  // 2.6 m short: still the first
  EXPECT_FALSE(out.reached);
  EXPECT_EQ(out.waypoint, 0);
  EXPECT_DOUBLE_EQ(out.u_d, 0.7);

  out = los.update({7.6, 0.0}, 0.0, 0.7);  // 2.4 m: reached, now towards (10, 10)
  EXPECT_TRUE(out.reached);
  EXPECT_EQ(out.reached_waypoint, 0);
  EXPECT_EQ(out.waypoint, 1);
  EXPECT_NEAR(out.psi_d, std::atan2(10.0, 2.4), 1e-12);
  EXPECT_DOUBLE_EQ(out.u_d, 0.0);  // psi_e = 1.34 rad > pi/5: turn on the spot first

  out = los.update({10.0, 8.0}, kPi / 2.0, 0.7);  // inside the last circle
  EXPECT_TRUE(out.reached);
  EXPECT_EQ(out.reached_waypoint, 1);
  EXPECT_TRUE(out.finished);
  EXPECT_EQ(out.waypoint, -1);
  EXPECT_DOUBLE_EQ(out.u_d, 0.0);
  EXPECT_TRUE(los.finished());

  // Standing inside two circles at once passes both in one step.
  los.set_path({0.0, 0.0}, {{1.0, 0.0}, {2.0, 0.0}, {50.0, 0.0}});
  out = los.update({1.5, 0.0}, 0.0, 0.0);
  EXPECT_EQ(out.reached_waypoint, 1);
  EXPECT_EQ(out.waypoint, 2);
}

// A unicycle that turns towards psi_d at a bounded rate and moves at u_d.
struct Unicycle {
  Eigen::Vector2d p;
  double psi;
  void step(const LosOutput& g, double dt) {
    const double max_rate = 0.5;
    psi = wrap_angle(psi + std::clamp(1.0 * g.psi_e, -max_rate, max_rate) * dt);
    const double u = g.u_d > 0.0 ? g.u_d : 0.0;
    p += u * dt * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  }
};

TEST(LosGuidance, LookAheadConvergesOntoThePath) {
  LosOptions options;
  options.law = LosLaw::kLookAhead;
  options.lookahead_m = 5.0;
  LosGuidance los(options);
  los.set_target({0.0, 0.0}, {300.0, 0.0});
  Unicycle boat{{0.0, 20.0}, 0.0};  // 20 m to the left of the path, heading along it

  LosOutput first = los.update(boat.p, boat.psi, 0.0);
  EXPECT_NEAR(first.cross_track_m, 20.0, 1e-12);            // left of the path is positive
  EXPECT_NEAR(first.psi_d, -std::atan(20.0 / 5.0), 1e-12);  // steer right, towards it

  double worst_late = 0.0;
  for (int k = 0; k < 3000; ++k) {  // 300 s at 10 Hz
    const LosOutput g = los.update(boat.p, boat.psi, 0.7);
    if (k >= 1500) worst_late = std::max(worst_late, std::abs(g.cross_track_m));
    boat.step(g, 0.1);
  }
  EXPECT_LT(worst_late, 0.1);
  EXPECT_GT(boat.p.x(), 100.0);

  // Pure pursuit from the same start reaches the waypoint but does not hold the line.
  LosGuidance pursuit;
  pursuit.set_target({0.0, 0.0}, {60.0, 0.0});
  Unicycle chase{{0.0, 20.0}, 0.0};
  bool reached = false;
  for (int k = 0; k < 3000 && !reached; ++k) {
    const LosOutput g = pursuit.update(chase.p, chase.psi, 0.7);
    reached = g.reached;
    chase.step(g, 0.1);
  }
  EXPECT_TRUE(reached);
}

TEST(LosGuidance, PurePursuitVisitsASquareInOrderAcrossTheSeam) {
  LosGuidance los;
  // Counter-clockwise square west of the origin: the legs heading west cross psi = +-pi.
  const std::vector<Eigen::Vector2d> square{{-40.0, 0.0}, {-40.0, -40.0}, {0.0, -40.0}, {0.0, 0.0}};
  los.set_path({0.0, 0.0}, square);
  Unicycle boat{{0.0, 0.0}, kPi - 0.05};
  std::vector<int> order;
  for (int k = 0; k < 20000 && !los.finished(); ++k) {
    const LosOutput g = los.update(boat.p, boat.psi, 0.7);
    if (g.reached) order.push_back(g.reached_waypoint);
    boat.step(g, 0.1);
  }
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LE(boat.p.norm(), 2.5 + 0.07 + 1e-9);
}

}  // namespace
}  // namespace waverley::agent
