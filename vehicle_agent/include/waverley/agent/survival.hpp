// Survival functions of an energy H (SPEC §3): S_H(E) = P(H > E).
//  - Gaussian (the paper): S_H(E) = 1 - Phi((E - mu)/sigma); sigma = 0 is the step at mu.
//  - Empirical, from scenario samples of H (e.g. the per-scenario sums of a plan's remaining
//    legs, SPEC §8): the fraction of samples strictly greater than E.
#pragma once

#include "waverley/core/normal.hpp"

#include <vector>

namespace waverley::agent {

using core::normal_cdf;  // Phi(z)

struct Gaussian {
  double mean = 0.0;
  double std = 0.0;
};

double gaussian_survival(const Gaussian& h, double e);

class EmpiricalSurvival {
 public:
  EmpiricalSurvival() = default;
  explicit EmpiricalSurvival(std::vector<double> samples);  // NaNs are dropped
  // P(H > e) over the samples; 0 when there are none.
  double operator()(double e) const;
  bool empty() const { return sorted_.empty(); }
  int size() const { return static_cast<int>(sorted_.size()); }

 private:
  std::vector<double> sorted_;
};

}  // namespace waverley::agent
