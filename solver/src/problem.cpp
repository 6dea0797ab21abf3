#include "waverley/solver/problem.hpp"

#include <cmath>
#include <string>

#include "waverley/solver/risk.hpp"

namespace waverley::solver {

bool Problem::IsValid(std::string* error) const {
  auto fail = [error](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  };
  if (num_nodes < 1) return fail("num_nodes: must be >= 1");
  const size_t n = static_cast<size_t>(num_nodes);
  if (cost.size() != n * n) {
    return fail("cost: expected " + std::to_string(n * n) + " entries (num_nodes^2), got " +
                std::to_string(cost.size()));
  }
  if (rewards.size() != n) {
    return fail("rewards: expected " + std::to_string(n) + " entries, got " +
                std::to_string(rewards.size()));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(rewards[i]) || rewards[i] < 0.0) {
      return fail("rewards[" + std::to_string(i) + "]: must be finite and >= 0");
    }
    for (size_t j = 0; j < n; ++j) {
      const double c = cost[i * n + j];
      if (i != j && (!std::isfinite(c) || c < 0.0)) {
        return fail("cost[" + std::to_string(i) + "][" + std::to_string(j) +
                    "]: must be finite and >= 0");
      }
    }
  }
  if (vehicles.empty()) return fail("vehicles: at least one vehicle is needed");
  std::vector<char> in_prefix(n, 0);
  for (size_t v = 0; v < vehicles.size(); ++v) {
    const auto& spec = vehicles[v];
    const std::string at = "vehicles[" + std::to_string(v) + "]";
    if (!std::isfinite(spec.budget) || spec.budget < 0.0) {
      return fail(at + ".budget: must be finite and >= 0");
    }
    if (spec.start < 0 || spec.start >= num_nodes) return fail(at + ".start: node out of range");
    if (spec.end < 0 || spec.end >= num_nodes) return fail(at + ".end: node out of range");
    for (size_t k = 0; k < spec.fixed_prefix.size(); ++k) {
      const int p = spec.fixed_prefix[k];
      const std::string pat = at + ".fixed_prefix[" + std::to_string(k) + "]";
      if (p < 0 || p >= num_nodes) return fail(pat + ": node out of range");
      if (p == spec.start || p == spec.end) return fail(pat + ": is the start or end node");
      if (in_prefix[p]) return fail(pat + ": node already in a fixed prefix");
      in_prefix[p] = 1;
    }
  }
  for (size_t w = 0; w < vehicles.size(); ++w) {
    if (in_prefix[vehicles[w].start] || in_prefix[vehicles[w].end]) {
      return fail("vehicles[" + std::to_string(w) + "]: start or end node is in a fixed prefix");
    }
  }
  if (scenarios != nullptr) {
    if (scenarios->num_nodes() != num_nodes) {
      return fail("scenarios: num_nodes differs from the problem's");
    }
    std::string why;
    if (!scenarios->IsValid(&why)) return fail("scenarios: " + why);
  }
  return true;
}

Problem MakeEuclideanProblem(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& rewards, int num_vehicles, double budget,
                             int start, int end) {
  Problem p;
  p.num_nodes = static_cast<int>(x.size());
  const size_t n = x.size();
  p.cost.assign(n * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (i != j) p.cost[i * n + j] = std::hypot(x[i] - x[j], y[i] - y[j]);
    }
  }
  p.rewards = rewards;
  VehicleSpec spec;
  spec.budget = budget;
  spec.start = start;
  spec.end = end;
  p.vehicles.assign(static_cast<size_t>(num_vehicles), spec);
  return p;
}

}  // namespace waverley::solver
