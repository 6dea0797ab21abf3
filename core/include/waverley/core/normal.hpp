// The standard normal distribution: what the risk figures (P(energy > budget) under a Gaussian
// sum), the chance constraint's z, the normality test and the calibration report all use.
#pragma once

namespace waverley::core {

// P(Z <= x).
double normal_cdf(double x);
// P(Z > x), computed directly (not 1 - cdf) so that far tails keep their precision.
double normal_survival(double x);
// Phi^-1(p): Acklam's rational approximation refined by one Newton step to full double
// precision; -inf for p <= 0, +inf for p >= 1.
double normal_quantile(double p);

}  // namespace waverley::core
