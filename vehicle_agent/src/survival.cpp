#include "waverley/agent/survival.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace waverley::agent {

double gaussian_survival(const Gaussian& h, double e) {
  if (!(h.std > 0.0)) return e < h.mean ? 1.0 : 0.0;
  // 1 - Phi(z) = Phi(-z) = erfc(z / sqrt 2) / 2, accurate in the upper tail too.
  return 0.5 * std::erfc((e - h.mean) / (h.std * std::sqrt(2.0)));
}

EmpiricalSurvival::EmpiricalSurvival(std::vector<double> samples) : sorted_(std::move(samples)) {
  std::erase_if(sorted_, [](double v) { return std::isnan(v); });
  std::sort(sorted_.begin(), sorted_.end());
}

double EmpiricalSurvival::operator()(double e) const {
  if (sorted_.empty()) return 0.0;
  const auto above = sorted_.end() - std::upper_bound(sorted_.begin(), sorted_.end(), e);
  return static_cast<double>(above) / static_cast<double>(sorted_.size());
}

}  // namespace waverley::agent
