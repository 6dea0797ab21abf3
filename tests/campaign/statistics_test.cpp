// The campaign's statistics against known values: Wilson intervals from Newcombe (1998),
// Table I, and Student-t quantiles from standard tables.
#include "waverley/campaign/statistics.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace waverley::campaign {
namespace {

TEST(WilsonInterval, MatchesNewcombesTable) {
  // Newcombe 1998, Statistics in Medicine 17:857, Table I, method 3 (score, no correction).
  const Interval a = wilson_interval(81, 263);
  EXPECT_NEAR(a.low, 0.2553, 5e-5);
  EXPECT_NEAR(a.high, 0.3662, 5e-5);
  const Interval b = wilson_interval(15, 148);
  EXPECT_NEAR(b.low, 0.0624, 5e-5);
  EXPECT_NEAR(b.high, 0.1605, 5e-5);
  const Interval c = wilson_interval(0, 20);
  EXPECT_EQ(c.low, 0.0);
  EXPECT_NEAR(c.high, 0.1611, 5e-5);
  const Interval d = wilson_interval(1, 29);
  EXPECT_NEAR(d.low, 0.0061, 5e-5);
  EXPECT_NEAR(d.high, 0.1718, 5e-5);
}

TEST(WilsonInterval, AllOrNoneStillHasAnInterval) {
  // No stranding in 1,000 runs is not a rate of exactly 0: the upper bound is 3.8 per 1,000.
  const Interval none = wilson_interval(0, 1000);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.00383, 1e-5);
  const Interval all = wilson_interval(1000, 1000);
  EXPECT_NEAR(all.low, 1.0 - 0.00383, 1e-5);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(0, 0), std::invalid_argument);
}

TEST(StudentT, QuantilesMatchTables) {
  EXPECT_NEAR(student_t_975(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t_975(9), 2.262, 1e-3);
  EXPECT_NEAR(student_t_975(30), 2.042, 1e-3);
  EXPECT_NEAR(student_t_975(40), 2.021, 1e-3);
  EXPECT_NEAR(student_t_975(120), 1.980, 1e-3);
  EXPECT_NEAR(student_t_975(100000), 1.960, 1e-3);
}

TEST(MeanEstimate, IntervalOfAKnownSample) {
  const MeanEstimate e = estimate_mean({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_NEAR(e.std, 1.2909944, 1e-7);
  // 2.5 +- t(3) 1.2910 / 2 = 2.5 +- 2.0542
  EXPECT_NEAR(e.ci95.low, 0.4457, 1e-3);
  EXPECT_NEAR(e.ci95.high, 4.5543, 1e-3);
  const MeanEstimate one = estimate_mean({7.0});
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.ci95.low, 7.0);
}

TEST(MeanEstimate, PairedDifferenceRemovesTheCommonPart) {
  // Two policies on the same runs: large spread run to run, a constant difference of 1.
  const std::vector<double> a = {10.0, 20.0, 30.0, 40.0};
  const std::vector<double> b = {9.0, 19.0, 29.0, 39.0};
  const MeanEstimate d = estimate_paired_difference(a, b);
  EXPECT_DOUBLE_EQ(d.mean, 1.0);
  EXPECT_DOUBLE_EQ(d.std, 0.0);
  EXPECT_GT(estimate_mean(a).std, 10.0);
  EXPECT_THROW(estimate_paired_difference(a, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::campaign
