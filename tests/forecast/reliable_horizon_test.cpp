// The reliable horizon on constructed errors whose band and crossing are known in closed form.
#include "waverley/forecast/reliable_horizon.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::forecast {
namespace {

// Errors at horizon t: c t^2 times {-1, -0.5, 0, 0.5, 1}, whose 97.5 % quantile (linear between
// order statistics: position 3.9 of 0..4) is 0.95 c t^2; the planner's sigma grows as s t.
std::vector<HorizonErrors> quadratic_errors(double c, double s, int last) {
  std::vector<HorizonErrors> out;
  for (int t = 1; t <= last; ++t) {
    const double scale = c * t * t;
    out.push_back({double(t), {-scale, -0.5 * scale, 0.0, 0.5 * scale, scale}, s * t});
  }
  return out;
}

TEST(Quantile, IsLinearBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({-1.0, -0.5, 0.0, 0.5, 1.0}, 0.975), 0.95);
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
}

TEST(ReliableHorizon, CrossesWhereTheBandMeetsTheOffset) {
  // Band 0.95 c t^2 against 1.96 s t: they meet at t = 1.96 s / (0.95 c). With s chosen so
  // that this is 10 s, the crossing falls on an evaluated horizon.
  const double c = 2.0;
  const double z95 = 1.959963984540054;
  const double s = 10.0 * 0.95 * c / z95;
  const ReliableHorizon h = reliable_horizon(quadratic_errors(c, s, 60), 0.95);
  EXPECT_TRUE(h.crossed);
  EXPECT_NEAR(h.horizon_s, 10.0, 1e-9);
}

TEST(ReliableHorizon, InterpolatesBetweenHorizons) {
  // Meeting at 10.5 s: margin m(t) = 1.96 s t - 0.95 c t^2 is positive at 10 and negative at
  // 11, and the answer is the straight line's zero between them.
  const double c = 1.0;
  const double z95 = 1.959963984540054;
  const double s = 10.5 * 0.95 * c / z95;
  const auto margin = [&](double t) { return z95 * s * t - 0.95 * c * t * t; };
  const double expected = 10.0 + margin(10.0) / (margin(10.0) - margin(11.0));
  const ReliableHorizon h = reliable_horizon(quadratic_errors(c, s, 60), 0.95);
  EXPECT_TRUE(h.crossed);
  EXPECT_NEAR(h.horizon_s, expected, 1e-9);
  EXPECT_GT(h.horizon_s, 10.0);
  EXPECT_LT(h.horizon_s, 10.5);  // the chord of a concave margin meets zero early
}

TEST(ReliableHorizon, FiftyPercentUsesItsOwnBandAndOffset) {
  // At 50 %: the band's quantile at 0.75 (position 3 of 0..4) is 0.5 c t^2, the offset
  // 0.674 s t; they meet at t = 0.674 s / (0.5 c).
  const double c = 1.0;
  const double z50 = 0.6744897501960817;
  const double s = 20.0 * 0.5 * c / z50;
  const ReliableHorizon h = reliable_horizon(quadratic_errors(c, s, 60), 0.5);
  EXPECT_TRUE(h.crossed);
  EXPECT_NEAR(h.horizon_s, 20.0, 1e-9);
}

TEST(ReliableHorizon, SaysWhenTheBandNeverLeaves) {
  const ReliableHorizon h = reliable_horizon(quadratic_errors(1e-6, 10.0, 30), 0.95);
  EXPECT_FALSE(h.crossed);
  EXPECT_EQ(h.horizon_s, 30.0);
}

TEST(ReliableHorizon, OneSidedBiasCountsToo) {
  // All errors positive (the forecast always low): the upper band alone crosses.
  std::vector<HorizonErrors> errors;
  for (int t = 1; t <= 20; ++t) errors.push_back({double(t), {0.1 * t * t, 0.1 * t * t}, 1.0 * t});
  // 0.1 t^2 = 1.96 t at t = 19.6.
  const ReliableHorizon h = reliable_horizon(errors, 0.95);
  EXPECT_TRUE(h.crossed);
  EXPECT_GT(h.horizon_s, 19.0);
  EXPECT_LT(h.horizon_s, 20.0);
}

TEST(ReliableHorizon, RejectsHorizonsOutOfOrder) {
  std::vector<HorizonErrors> errors = {{2.0, {0.0}, 1.0}, {1.0, {0.0}, 1.0}};
  EXPECT_THROW(reliable_horizon(errors, 0.95), std::invalid_argument);
  EXPECT_THROW(reliable_horizon({{1.0, {}, 1.0}}, 0.95), std::invalid_argument);
  EXPECT_THROW(reliable_horizon({{1.0, {0.0}, 1.0}}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::forecast
