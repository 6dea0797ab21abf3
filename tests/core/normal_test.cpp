#include <gtest/gtest.h>

#include <cmath>

#include "waverley/core/normal.hpp"

namespace waverley::core {
namespace {

TEST(Normal, KnownValues) {
  EXPECT_DOUBLE_EQ(normal_cdf(0.0), 0.5);
  EXPECT_NEAR(normal_cdf(1.96), 0.9750021048517795, 1e-15);
  EXPECT_NEAR(normal_survival(1.96), 1.0 - 0.9750021048517795, 1e-15);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167813, 1e-12);
}

TEST(Normal, SurvivalKeepsFarTails) {
  // 1 - cdf would round to 0 here.
  EXPECT_NEAR(normal_survival(10.0) / 7.619853024160527e-24, 1.0, 1e-12);
  EXPECT_NEAR(normal_cdf(-10.0) / 7.619853024160527e-24, 1.0, 1e-12);
}

TEST(Normal, QuantileInvertsCdfInEveryRegion) {
  // Both tails (p < 0.02425 and p > 0.97575) and the centre of Acklam's approximation. Above
  // x = 5 the cdf itself is too close to 1 for a double to tell x apart.
  for (double x = -7.0; x <= 5.0; x += 0.25) {
    EXPECT_NEAR(normal_quantile(normal_cdf(x)), x, 1e-9 * (1.0 + std::abs(x))) << x;
  }
  for (double p : {1e-12, 0.001, 0.02425, 0.3, 0.5, 0.9, 0.97575, 0.999999}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-14 + 1e-12 * p) << p;
  }
}

TEST(Normal, QuantileAtTheEnds) {
  EXPECT_EQ(normal_quantile(0.0), -INFINITY);
  EXPECT_EQ(normal_quantile(1.0), INFINITY);
}

}  // namespace
}  // namespace waverley::core
