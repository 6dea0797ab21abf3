#include "waverley/solver/risk.hpp"

#include <cmath>
#include <stdexcept>

namespace waverley::solver {

const char* RiskModeName(RiskMode mode) { return core::name_of(mode).data(); }

bool RiskOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    if (error != nullptr) *error = "risk.alpha: must be in (0, 1)";
    return false;
  }
  if (!std::isfinite(z)) {
    if (error != nullptr) *error = "risk.z: must be finite (< 0 for automatic)";
    return false;
  }
  return true;
}

double RiskOptions::EffectiveZ() const { return z >= 0.0 ? z : NormalQuantile(1.0 - alpha); }

ScenarioMatrix::ScenarioMatrix(int num_nodes, int num_scenarios, std::vector<float> samples)
    : n_(num_nodes), ns_(num_scenarios), storage_(std::move(samples)) {
  if (n_ < 0 || ns_ < 1 ||
      storage_.size() != static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_) *
                             static_cast<std::size_t>(ns_)) {
    throw std::invalid_argument("scenarios: expected num_nodes^2 * num_scenarios samples");
  }
  data_ = storage_.data();
  ComputeMoments();
}

ScenarioMatrix ScenarioMatrix::View(int num_nodes, int num_scenarios, const float* data,
                                    std::vector<double> mean, std::vector<double> stddev) {
  if (num_nodes < 0 || num_scenarios < 1 || data == nullptr) {
    throw std::invalid_argument("scenarios: view needs num_nodes >= 0, NS >= 1 and data");
  }
  ScenarioMatrix m;
  m.n_ = num_nodes;
  m.ns_ = num_scenarios;
  m.data_ = data;
  if (mean.empty() || stddev.empty()) {
    m.ComputeMoments();
  } else {
    m.SetMoments(std::move(mean), std::move(stddev));
  }
  return m;
}

void ScenarioMatrix::SetMoments(std::vector<double> mean, std::vector<double> stddev) {
  const std::size_t legs = static_cast<std::size_t>(n_) * n_;
  if (mean.size() != legs || stddev.size() != legs) {
    throw std::invalid_argument("scenarios: mean and stddev need num_nodes^2 entries each");
  }
  mean_ = std::move(mean);
  std_ = std::move(stddev);
}

void ScenarioMatrix::ComputeMoments() {
  const std::size_t legs = static_cast<std::size_t>(n_) * n_;
  mean_.assign(legs, 0.0);
  std_.assign(legs, 0.0);
  for (std::size_t leg = 0; leg < legs; ++leg) {
    const float* s = data_ + leg * ns_;
    double sum = 0.0;
    for (int k = 0; k < ns_; ++k) sum += s[k];
    const double mean = sum / ns_;
    double ss = 0.0;
    for (int k = 0; k < ns_; ++k) ss += (s[k] - mean) * (s[k] - mean);
    mean_[leg] = mean;
    std_[leg] = ns_ > 1 ? std::sqrt(ss / (ns_ - 1)) : 0.0;
  }
}

bool ScenarioMatrix::IsValid(std::string* error) const {
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (i == j) continue;
      const float* s = Leg(i, j);
      bool ok = std::isfinite(Mean(i, j)) && std::isfinite(StdDev(i, j)) && StdDev(i, j) >= 0.0;
      for (int k = 0; ok && k < ns_; ++k) ok = std::isfinite(s[k]);
      if (!ok) {
        if (error != nullptr) {
          *error = "leg " + std::to_string(i) + " -> " + std::to_string(j) + ": not finite";
        }
        return false;
      }
    }
  }
  return true;
}

RouteRisk EvaluateRouteRisk(const ScenarioMatrix& scenarios, const std::vector<int>& route,
                            double budget) {
  RouteRisk r;
  if (route.size() < 2) return r;
  const int ns = scenarios.num_scenarios();
  std::vector<double> sums(static_cast<std::size_t>(ns), 0.0);
  double var = 0.0;
  for (std::size_t k = 1; k < route.size(); ++k) {
    const int i = route[k - 1];
    const int j = route[k];
    r.mean += scenarios.Mean(i, j);
    var += scenarios.Variance(i, j);
    const float* leg = scenarios.Leg(i, j);
    for (int s = 0; s < ns; ++s) sums[s] += leg[s];
  }
  r.stddev = std::sqrt(var);
  if (r.stddev > 0.0) {
    r.p_exceed_gaussian = NormalSurvival((budget - r.mean) / r.stddev);
  } else {
    r.p_exceed_gaussian = r.mean > budget ? 1.0 : 0.0;
  }
  int over = 0;
  for (int s = 0; s < ns; ++s) over += sums[s] > budget ? 1 : 0;
  r.p_exceed_scenarios = static_cast<double>(over) / ns;
  return r;
}

bool RouteSatisfiesRisk(const ScenarioMatrix& scenarios, const RiskOptions& options,
                        const std::vector<int>& route, double budget) {
  switch (options.mode) {
    case RiskMode::kExpected:
      return true;
    case RiskMode::kGaussian: {
      double mean = 0.0;
      double var = 0.0;
      for (std::size_t k = 1; k < route.size(); ++k) {
        mean += scenarios.Mean(route[k - 1], route[k]);
        var += scenarios.Variance(route[k - 1], route[k]);
      }
      return mean + options.EffectiveZ() * std::sqrt(var) <= budget;
    }
    case RiskMode::kScenarios: {
      const int ns = scenarios.num_scenarios();
      // Compare counts, not fractions, so that alpha * NS on an integer is not lost to rounding.
      const int allowed = static_cast<int>(std::floor(options.alpha * ns + 1e-9));
      std::vector<double> sums(static_cast<std::size_t>(ns), 0.0);
      for (std::size_t k = 1; k < route.size(); ++k) {
        const float* leg = scenarios.Leg(route[k - 1], route[k]);
        for (int s = 0; s < ns; ++s) sums[s] += leg[s];
      }
      int over = 0;
      for (int s = 0; s < ns; ++s) over += sums[s] > budget ? 1 : 0;
      return over <= allowed;
    }
  }
  return true;
}

}  // namespace waverley::solver
