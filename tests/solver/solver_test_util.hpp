// Random instances for the solver tests, generated from raw std::mt19937_64 output (portable:
// the standard distributions are not).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <fstream>

#include "waverley/solver/instance.hpp"
#include "waverley/solver/problem.hpp"

namespace waverley::solver::testing {

class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : gen_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen_() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) {
    return lo + static_cast<int>(gen_() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::mt19937_64 gen_;
};

struct RandomSpec {
  int customers = 10;
  int vehicles = 2;
  bool asymmetric = false;       // direction-dependent costs (a current), triangle inequality kept
  bool non_metric = false;       // random per-leg factors: asymmetric and no triangle inequality
  bool separate_end = true;      // node n-1 is the end; otherwise routes return to node 0
  double budget_fraction = 0.4;  // budget as a fraction of the square's perimeter
};

// Points in a 100 x 100 square, integer rewards 1..10.
inline Problem RandomProblem(std::uint64_t seed, const RandomSpec& s) {
  TestRng rng(seed);
  const int n = s.customers + (s.separate_end ? 2 : 1);
  std::vector<double> x(n), y(n), r(n);
  for (int i = 0; i < n; ++i) {
    x[i] = rng.Uniform(0, 100);
    y[i] = rng.Uniform(0, 100);
    r[i] = rng.Int(1, 10);
  }
  const int end = s.separate_end ? n - 1 : 0;
  r[0] = 0;
  r[end] = 0;
  Problem p = MakeEuclideanProblem(x, y, r, s.vehicles, s.budget_fraction * 400.0, 0, end);
  if (s.asymmetric) {
    // A current from a random direction: a leg costs d * (1 + beta * cos(heading - current)).
    // The unit ball of this gauge is an ellipse with a focus at the origin (convex), so the
    // costs stay a quasi-metric: asymmetric, but with the triangle inequality, like energies.
    const double current = rng.Uniform(0, 6.283185307179586);
    const double beta = rng.Uniform(0.2, 0.6);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const double heading = std::atan2(y[j] - y[i], x[j] - x[i]);
        p.cost[static_cast<size_t>(i) * n + j] *= 1.0 + beta * std::cos(heading - current);
      }
    }
  }
  if (s.non_metric) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j) p.cost[static_cast<size_t>(i) * n + j] *= rng.Uniform(0.8, 1.6);
      }
    }
  }
  // Vehicles of different budgets make the partition part of the DP matter.
  for (int v = 0; v < s.vehicles; ++v) p.vehicles[v].budget *= 1.0 - 0.15 * v;
  return p;
}

// A Chao TOP benchmark instance from the shared data, by name (e.g. "p4.2.e").
inline Problem LoadChao(const std::string& name) {
  std::ifstream in(std::string(WAVERLEY_SHARED_DIR) + "/benchmarks/top/chao/" + name + ".txt");
  EXPECT_TRUE(in.good()) << name;
  return ReadChaoTop(in);
}

}  // namespace waverley::solver::testing
