// The statistics a campaign reports: means with Student-t confidence intervals, proportions with
// Wilson score intervals (which stay inside [0, 1] and do not collapse at 0 or n successes, as
// the normal approximation does: a stranded rate of 0 in 1,000 runs still has an upper bound),
// and paired differences (every policy flies the same truth per run, so the difference per run
// has far less variance than the difference of the means).
#pragma once

#include <cstddef>
#include <vector>

namespace waverley::campaign {

struct Interval {
  double low = 0.0, high = 0.0;
};

// The two-sided (1 - alpha) Wilson score interval of `successes` in `trials` (trials > 0;
// 0 <= successes <= trials). Throws std::invalid_argument otherwise.
Interval wilson_interval(std::size_t successes, std::size_t trials, double alpha = 0.05);

// The 0.975 quantile of Student's t with `dof` degrees of freedom (>= 1): exact to 4 digits.
double student_t_975(std::size_t dof);

struct MeanEstimate {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for n < 2
  Interval ci95;     // mean +- t_{0.975, n-1} std / sqrt(n); the mean itself for n < 2
};
MeanEstimate estimate_mean(const std::vector<double>& x);

// The mean of a - b run by run (equal lengths), with its interval.
MeanEstimate estimate_paired_difference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace waverley::campaign
