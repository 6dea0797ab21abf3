// Risk of running out of energy. A ScenarioMatrix holds, per leg, NS energy samples drawn with
// common random numbers (scenario s is the same vehicle model and weather on every leg), so the
// energy of a route in scenario s is the sum of its legs' samples s: exact under correlation and
// skew, where a Gaussian sum of independent legs is optimistic.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "waverley/core/enum_names.hpp"
#include "waverley/core/normal.hpp"

namespace waverley::solver {

enum class RiskMode {
  kExpected,   // plan on mean leg energies (the paper); risk is only reported
  kGaussian,   // route feasible when mean + z * sigma <= budget, sigma^2 = sum of leg variances
  kScenarios,  // route feasible when the fraction of scenarios whose sum exceeds budget <= alpha
};
inline constexpr core::EnumName<RiskMode> kRiskModeNames[] = {
    {RiskMode::kExpected, "expected"},
    {RiskMode::kGaussian, "gaussian"},
    {RiskMode::kScenarios, "scenarios"},
};
constexpr const auto& enum_names(RiskMode) { return kRiskModeNames; }
const char* RiskModeName(RiskMode mode);  // "expected", "gaussian", "scenarios"

struct RiskOptions {
  RiskMode mode = RiskMode::kExpected;
  double alpha = 0.05;  // largest P(route energy > budget) allowed (kGaussian, kScenarios)
  // z for kGaussian; < 0 means Phi^-1(1 - alpha).
  double z = -1.0;
  bool IsValid(std::string* error) const;
  double EffectiveZ() const;  // z, or Phi^-1(1 - alpha) when z < 0
};

// Per-leg samples, stored [i][j][s]: the NS samples of leg i -> j are contiguous. Either owns
// its samples or views memory the caller keeps alive for as long as the matrix is used (so that
// energy_model's matrix can be planned on without a copy). Means and standard deviations may be
// given (e.g. from more draws than the kept scenarios); otherwise they come from the samples.
class ScenarioMatrix {
 public:
  ScenarioMatrix() = default;
  // Owning: samples.size() must be n * n * num_scenarios.
  ScenarioMatrix(int num_nodes, int num_scenarios, std::vector<float> samples);
  // Non-owning view of n * n * num_scenarios floats at `data`. `mean` and `stddev` (row-major
  // n * n) may be empty, then they are computed from the samples.
  static ScenarioMatrix View(int num_nodes, int num_scenarios, const float* data,
                             std::vector<double> mean = {}, std::vector<double> stddev = {});
  // Replaces the per-leg moments (row-major n * n each), e.g. with ones from more draws.
  void SetMoments(std::vector<double> mean, std::vector<double> stddev);

  int num_nodes() const { return n_; }
  int num_scenarios() const { return ns_; }
  const float* Leg(int i, int j) const {
    return data_ + (static_cast<std::size_t>(i) * n_ + j) * ns_;
  }
  double Mean(int i, int j) const { return mean_[static_cast<std::size_t>(i) * n_ + j]; }
  double StdDev(int i, int j) const { return std_[static_cast<std::size_t>(i) * n_ + j]; }
  double Variance(int i, int j) const { return StdDev(i, j) * StdDev(i, j); }
  // Row-major n * n matrix of the leg means (the cost matrix to plan on).
  const std::vector<double>& Means() const { return mean_; }
  // Checks sizes and finiteness; names the offending leg in *error.
  bool IsValid(std::string* error) const;

 private:
  void ComputeMoments();

  int n_ = 0;
  int ns_ = 0;
  std::vector<float> storage_;
  const float* data_ = nullptr;
  std::vector<double> mean_;
  std::vector<double> std_;
};

struct RouteRisk {
  double mean = 0.0;                // sum of leg means
  double stddev = 0.0;              // sqrt of the sum of leg variances (independent legs)
  double p_exceed_gaussian = 0.0;   // 1 - Phi((budget - mean) / stddev)
  double p_exceed_scenarios = 0.0;  // fraction of scenarios whose route sum > budget
};

// Risk of the full node sequence `route` (start ... end) against `budget`.
RouteRisk EvaluateRouteRisk(const ScenarioMatrix& scenarios, const std::vector<int>& route,
                            double budget);
// Whether `route` satisfies the risk constraint of `options` (always true for kExpected).
bool RouteSatisfiesRisk(const ScenarioMatrix& scenarios, const RiskOptions& options,
                        const std::vector<int>& route, double budget);
// The standard normal's quantile and survival function P(Z > x), as the solver's callers name
// them; the one implementation is waverley/core/normal.hpp.
inline double NormalQuantile(double p) { return core::normal_quantile(p); }
inline double NormalSurvival(double x) { return core::normal_survival(x); }

}  // namespace waverley::solver
