#include "waverley/forecast/reliable_horizon.hpp"

#include "waverley/core/normal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waverley::forecast {

double quantile(std::vector<double> values, double q) {
  if (values.empty() || !(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("quantile: needs values and q in [0, 1]");
  }
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

ReliableHorizon reliable_horizon(const std::vector<HorizonErrors>& horizons, double coverage) {
  if (!(coverage > 0.0 && coverage < 1.0)) {
    throw std::invalid_argument("reliable horizon: coverage must be in (0, 1)");
  }
  if (horizons.empty()) throw std::invalid_argument("reliable horizon: no horizons");
  const double z = core::normal_quantile(0.5 + 0.5 * coverage);
  // Margin > 0: the error band is inside the planner's offset.
  double previous_margin = 0.0, previous_horizon = 0.0;
  for (std::size_t k = 0; k < horizons.size(); ++k) {
    const HorizonErrors& h = horizons[k];
    if (h.errors_j.empty() || !(h.planner_sigma_j >= 0.0) ||
        (k > 0 && !(h.horizon_s > previous_horizon))) {
      throw std::invalid_argument(
          "reliable horizon: each horizon needs errors, sigma >= 0 and a later time");
    }
    const double upper = quantile(h.errors_j, 0.5 + 0.5 * coverage);
    const double lower = quantile(h.errors_j, 0.5 - 0.5 * coverage);
    const double margin = z * h.planner_sigma_j - std::max(upper, -lower);
    if (margin <= 0.0) {
      if (k == 0 || previous_margin <= 0.0) return {true, h.horizon_s};
      const double fraction = previous_margin / (previous_margin - margin);
      return {true, previous_horizon + fraction * (h.horizon_s - previous_horizon)};
    }
    previous_margin = margin;
    previous_horizon = h.horizon_s;
  }
  return {false, previous_horizon};
}

}  // namespace waverley::forecast
