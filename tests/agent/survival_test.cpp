#include "waverley/agent/survival.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::agent {
namespace {

TEST(Survival, NormalCdfKnownValues) {
  EXPECT_DOUBLE_EQ(normal_cdf(0.0), 0.5);
  EXPECT_NEAR(normal_cdf(1.0), 0.8413447460685429, 1e-15);
  EXPECT_NEAR(normal_cdf(1.96), 0.9750021048517795, 1e-15);
  EXPECT_NEAR(normal_cdf(-1.644853626951), 0.05, 1e-12);
  EXPECT_NEAR(normal_cdf(-6.0), 9.865876450377e-10, 1e-20);
}

TEST(Survival, GaussianSurvivalIsOneMinusPhi) {
  const Gaussian h{1000.0, 100.0};
  EXPECT_DOUBLE_EQ(gaussian_survival(h, 1000.0), 0.5);
  EXPECT_NEAR(gaussian_survival(h, 1196.0), 1.0 - 0.9750021048517795, 1e-15);  // z = 1.96
  EXPECT_NEAR(gaussian_survival(h, 900.0), 0.8413447460685429, 1e-15);         // z = -1
  // Trial battery H_b = N(302,400, 275^2): at 301,800 J used, z = -2.1818, S = 0.98544.
  EXPECT_NEAR(gaussian_survival({302400.0, 275.0}, 301800.0), 0.985439, 1e-6);
  // Far tail: accurate where 1 - Phi would cancel to 0.
  EXPECT_NEAR(gaussian_survival(h, 1900.0) / 1.128588e-19, 1.0, 1e-5);  // z = 9
  // Degenerate sigma: a step at the mean.
  EXPECT_DOUBLE_EQ(gaussian_survival({5.0, 0.0}, 4.9), 1.0);
  EXPECT_DOUBLE_EQ(gaussian_survival({5.0, 0.0}, 5.0), 0.0);
}

TEST(Survival, EmpiricalIsTheFractionStrictlyAbove) {
  const EmpiricalSurvival s({4.0, 1.0, 3.0, 2.0, std::nan("")});
  EXPECT_EQ(s.size(), 4);
  EXPECT_DOUBLE_EQ(s(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s(2.0), 0.5);
  EXPECT_DOUBLE_EQ(s(2.5), 0.5);
  EXPECT_DOUBLE_EQ(s(3.99), 0.25);
  EXPECT_DOUBLE_EQ(s(4.0), 0.0);
  EXPECT_DOUBLE_EQ(EmpiricalSurvival()(1.0), 0.0);
}

}  // namespace
}  // namespace waverley::agent
