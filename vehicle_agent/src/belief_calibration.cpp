#include "waverley/agent/belief_calibration.hpp"

#include <algorithm>
#include <utility>

namespace waverley::agent {

const std::vector<double>& BeliefCalibration::probabilities() {
  static const std::vector<double> p = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
  return p;
}

void BeliefCalibration::boundary(double used_j, std::vector<double> quantiles) {
  if (quantiles.size() != probabilities().size()) return;
  open_.push_back({used_j, std::move(quantiles)});
}

void BeliefCalibration::route_changed() {
  // Those recorded on the way here predicted a route that is no longer flown; from now on the
  // new route's boundaries are scored.
  open_.clear();
}

BeliefScore BeliefCalibration::score(double used_j, bool home) const {
  BeliefScore s;
  if (!home) return s;
  for (const Boundary& b : open_) {
    const double actual = used_j - b.used_j;
    const std::vector<double>& q = b.quantiles;
    ++s.boundaries;
    if (actual >= q.front() && actual <= q.back()) ++s.covered90;
    // The tenths: between consecutive deciles (q[1] .. q[9] are 10 % .. 90 %).
    const auto below =
        std::count_if(q.begin() + 1, q.end() - 1, [&](double x) { return x < actual; });
    ++s.pit[static_cast<std::size_t>(below)];
  }
  return s;
}

}  // namespace waverley::agent
