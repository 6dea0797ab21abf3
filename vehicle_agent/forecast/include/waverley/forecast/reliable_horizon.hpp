// The paper's reliable horizon (SPEC §6): how far ahead a forecast of energy stays inside the
// planner's own uncertainty. At each horizon t the forecast errors (actual - forecast energy
// over the horizon, J) have a central band holding `coverage` of them; the planner's energy over
// t has the offset z * sigma_E(t), z the normal quantile of the same coverage (1.96 at 95 %,
// 0.674 at 50 %). The reliable horizon is the first t at which the error band reaches past the
// offset on either side, interpolated linearly between the horizons evaluated.
#pragma once

#include <string>
#include <vector>

namespace waverley::forecast {

struct HorizonErrors {
  double horizon_s = 0.0;
  std::vector<double> errors_j;  // actual - forecast energy over the horizon, one per forecast
  double planner_sigma_j = 0.0;  // sigma_E(t) of the planner's energy over the same time, >= 0
};

struct ReliableHorizon {
  // False when the band stayed inside the offset at every horizon evaluated: the horizon is
  // then at least horizon_s (the last one).
  bool crossed = false;
  double horizon_s = 0.0;
};

// The central band's half-widths (its quantiles at (1 -+ coverage) / 2, linear between order
// statistics) at each horizon, and the crossing. `horizons` in increasing horizon_s, each with at
// least one error; coverage in (0, 1). Throws std::invalid_argument otherwise.
ReliableHorizon reliable_horizon(const std::vector<HorizonErrors>& horizons, double coverage);

// The q-quantile of `values` (0 <= q <= 1), linear between order statistics (type 7).
double quantile(std::vector<double> values, double q);

}  // namespace waverley::forecast
