#include "waverley/campaign/statistics.hpp"

#include "waverley/core/normal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace waverley::campaign {

Interval wilson_interval(std::size_t successes, std::size_t trials, double alpha) {
  if (trials == 0 || successes > trials) {
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= trials, trials > 0");
  }
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("wilson_interval: alpha");
  const double z = core::normal_quantile(1.0 - alpha / 2.0);
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2n = z * z / n;
  const double centre = (p + z2n / 2.0) / (1.0 + z2n);
  const double half = z / (1.0 + z2n) * std::sqrt(p * (1.0 - p) / n + z2n / (4.0 * n));
  // At 0 (n) successes the lower (upper) bound is 0 (1) exactly; rounding would leave 1e-19.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

double student_t_975(std::size_t dof) {
  if (dof == 0) throw std::invalid_argument("student_t_975: dof must be >= 1");
  // Tabulated for small dof, where the series below is poor.
  static constexpr std::array<double, 30> kTable = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof <= kTable.size()) return kTable[dof - 1];
  // Cornish-Fisher expansion about the normal quantile (Abramowitz & Stegun 26.7.5).
  const double z = 1.959963984540054;
  const double v = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4.0 * v) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v) +
         (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v * v * v);
}

MeanEstimate estimate_mean(const std::vector<double>& x) {
  MeanEstimate e;
  e.n = x.size();
  if (x.empty()) return e;
  double sum = 0.0;
  for (double v : x) sum += v;
  e.mean = sum / static_cast<double>(e.n);
  e.ci95 = {e.mean, e.mean};
  if (e.n < 2) return e;
  double squares = 0.0;
  for (double v : x) squares += (v - e.mean) * (v - e.mean);
  e.std = std::sqrt(squares / static_cast<double>(e.n - 1));
  const double half = student_t_975(e.n - 1) * e.std / std::sqrt(static_cast<double>(e.n));
  e.ci95 = {e.mean - half, e.mean + half};
  return e;
}

MeanEstimate estimate_paired_difference(const std::vector<double>& a,
                                        const std::vector<double>& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("estimate_paired_difference: samples of unequal length");
  }
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return estimate_mean(d);
}

}  // namespace waverley::campaign
