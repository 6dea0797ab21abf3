#include "waverley/energy_model/normality.hpp"

#include <algorithm>
#include <cmath>

#include "waverley/core/normal.hpp"

namespace waverley::energy {

NormalityTest anderson_darling(std::vector<double>& x) {
  NormalityTest result;
  const auto n = static_cast<double>(x.size());
  if (x.size() < 8) return result;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1.0));
  if (!(sd > 0.0) || sd < 1e-12 * std::abs(mean)) return result;
  std::sort(x.begin(), x.end());
  const std::size_t count = x.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    // Clamp so that extreme tails (CDF rounding to 0 or 1) do not produce log(0).
    const double lo = std::clamp(core::normal_cdf((x[i] - mean) / sd), 1e-300, 1.0 - 1e-16);
    const double hi =
        std::clamp(core::normal_cdf((x[count - 1 - i] - mean) / sd), 1e-300, 1.0 - 1e-16);
    sum += (2.0 * static_cast<double>(i) + 1.0) * (std::log(lo) + std::log1p(-hi));
  }
  const double a2 = -n - sum / n;
  result.statistic = a2 * (1.0 + 0.75 / n + 2.25 / (n * n));
  result.rejected = result.statistic > kAndersonDarlingCritical5;
  result.tested = true;
  return result;
}

}  // namespace waverley::energy
