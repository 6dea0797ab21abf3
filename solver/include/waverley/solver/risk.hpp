// Risk of running out of energy. A ScenarioMatrix holds, per leg, NS energy samples drawn with
// common random numbers (scenario s is the same vehicle model and weather on every leg), so the
// energy of a route in scenario s is the sum of its legs' samples s: exact under correlation and
// skew, where a Gaussian sum of independent legs is optimistic.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace waverley::solver {

enum class RiskMode {
  kExpected,   // plan on mean leg energies (the paper)
  kGaussian,   // route feasible when mean + z * sigma <= budget, sigma^2 = sum of leg variances
  kScenarios,  // route feasible when the fraction of scenarios whose sum exceeds budget <= alpha
};

struct RiskOptions {
  RiskMode mode = RiskMode::kExpected;
  double alpha = 0.05;  // largest P(route energy > budget) allowed (kGaussian, kScenarios)
  // z for kGaussian; < 0 means Phi^-1(1 - alpha).
  double z = -1.0;
  bool IsValid(std::string* error) const;
};

class ScenarioMatrix {
 public:
  ScenarioMatrix() = default;
  // samples: row-major [i][j][s], n * n * num_scenarios floats.
  ScenarioMatrix(int num_nodes, int num_scenarios, std::vector<float> samples);

  int num_nodes() const { return n_; }
  int num_scenarios() const { return ns_; }
  const float* Leg(int i, int j) const {
    return samples_.data() + (static_cast<std::size_t>(i) * n_ + j) * ns_;
  }
  double Mean(int i, int j) const { return mean_[static_cast<std::size_t>(i) * n_ + j]; }
  double Variance(int i, int j) const { return var_[static_cast<std::size_t>(i) * n_ + j]; }
  // Row-major n * n matrix of the leg means (the cost matrix to plan on).
  const std::vector<double>& Means() const { return mean_; }

 private:
  int n_ = 0;
  int ns_ = 0;
  std::vector<float> samples_;
  std::vector<double> mean_;
  std::vector<double> var_;
};

struct RouteRisk {
  double mean = 0.0;    // sum of leg means
  double stddev = 0.0;  // sqrt of the sum of leg variances (independent legs)
  double p_exceed_gaussian = 0.0;   // 1 - Phi((budget - mean) / stddev)
  double p_exceed_scenarios = 0.0;  // fraction of scenarios whose route sum > budget
};

// Risk of the full node sequence `route` (start ... end) against `budget`.
RouteRisk EvaluateRouteRisk(const ScenarioMatrix& scenarios, const std::vector<int>& route,
                            double budget);
// Whether `route` satisfies the risk constraint of `options` (always true for kExpected).
bool RouteSatisfiesRisk(const ScenarioMatrix& scenarios, const RiskOptions& options,
                        const std::vector<int>& route, double budget);
// Standard normal quantile (Acklam's rational approximation, |error| < 1.2e-9).
double NormalQuantile(double p);

}  // namespace waverley::solver
