// Anderson-Darling normality test (case 3, estimated mean and variance): its size at 5 % on
// normal data and its power against a skewed alternative.
#include "waverley/energy_model/normality.hpp"

#include <gtest/gtest.h>

#include <random>

namespace waverley::energy {
namespace {

TEST(AndersonDarling, AcceptsNormalSamplesAtAboutTheNominalRate) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(1500.0, 40.0);
  const int trials = 1000;
  int rejected = 0;
  std::vector<double> x(500);
  for (int t = 0; t < trials; ++t) {
    for (double& v : x) v = normal(rng);
    const NormalityTest r = anderson_darling(x);
    ASSERT_TRUE(r.tested);
    rejected += r.rejected;
  }
  const double rate = static_cast<double>(rejected) / trials;
  // Binomial(1000, 0.05): sd 0.7 %; [3 %, 7 %] is about +-3 sd.
  EXPECT_GT(rate, 0.03);
  EXPECT_LT(rate, 0.07);
}

TEST(AndersonDarling, RejectsExponentialSamples) {
  std::mt19937_64 rng(43);
  std::exponential_distribution<double> expo(1.0);
  int rejected = 0;
  std::vector<double> x(200);
  for (int t = 0; t < 200; ++t) {
    for (double& v : x) v = expo(rng);
    rejected += anderson_darling(x).rejected;
  }
  EXPECT_GE(rejected, 198);
}

TEST(AndersonDarling, KnownValueAndDegenerateInput) {
  // Perfectly "normal" order statistics (the expected quantiles) give a tiny statistic.
  std::vector<double> q;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double p = (i + 0.5) / n;
    // Inverse normal CDF by bisection on erfc.
    double lo = -10.0, hi = 10.0;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    q.push_back(0.5 * (lo + hi));
  }
  const NormalityTest r = anderson_darling(q);
  EXPECT_TRUE(r.tested);
  EXPECT_LT(r.statistic, 0.1);
  EXPECT_FALSE(r.rejected);
  std::vector<double> constant(50, 3.0);
  EXPECT_FALSE(anderson_darling(constant).tested);
  std::vector<double> few{1.0, 2.0, 3.0};
  EXPECT_FALSE(anderson_darling(few).tested);
}

}  // namespace
}  // namespace waverley::energy
