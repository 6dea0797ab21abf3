// The heuristic reaches the proven optimum on random small instances, and the DP itself agrees
// with brute force on tiny ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "solver_test_util.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

using testing::RandomProblem;
using testing::RandomSpec;

// Best reward by enumerating every assignment of customers to vehicles (or none) and every
// order: only for a handful of customers.
double BruteForce(const Problem& p) {
  const int n = p.num_nodes;
  std::vector<int> cust;
  for (int i = 0; i < n; ++i) {
    bool special = false;
    for (const auto& v : p.vehicles) special |= (i == v.start || i == v.end);
    if (!special) cust.push_back(i);
  }
  const int k = static_cast<int>(cust.size());
  const int m = static_cast<int>(p.vehicles.size());
  // For every subset and vehicle: can some order of it fit?
  auto fits = [&](int v, unsigned mask) {
    std::vector<int> nodes;
    for (int b = 0; b < k; ++b) {
      if (mask & (1u << b)) nodes.push_back(cust[b]);
    }
    std::sort(nodes.begin(), nodes.end());
    const auto& spec = p.vehicles[v];
    do {
      double c = 0.0;
      int at = spec.start;
      for (int i : nodes) {
        c += p.Cost(at, i);
        at = i;
      }
      c += p.Cost(at, spec.end);
      if (c <= spec.budget * (1 + 1e-10)) return true;
    } while (std::next_permutation(nodes.begin(), nodes.end()));
    return false;
  };
  double best = 0.0;
  std::vector<int> assign(k, 0);  // 0 = unvisited, v + 1 = vehicle v
  while (true) {
    std::vector<unsigned> masks(m, 0);
    double reward = 0.0;
    for (int b = 0; b < k; ++b) {
      if (assign[b] > 0) {
        masks[assign[b] - 1] |= 1u << b;
        reward += p.rewards[cust[b]];
      }
    }
    if (reward > best) {
      bool ok = true;
      for (int v = 0; v < m && ok; ++v) {
        if (masks[v] == 0) continue;
        // The product's rule: a vehicle that cannot go straight from start to end stays home,
        // even where a detour would be cheaper (costs without the triangle inequality).
        const auto& spec = p.vehicles[v];
        ok = p.Cost(spec.start, spec.end) <= spec.budget * (1 + 1e-10) && fits(v, masks[v]);
      }
      if (ok) best = reward;
    }
    int b = 0;
    while (b < k && ++assign[b] > m) assign[b++] = 0;
    if (b == k) break;
  }
  return best;
}

TEST(ExactSolver, MatchesBruteForceOnTinyInstances) {
  for (int seed = 0; seed < 12; ++seed) {
    RandomSpec s;
    s.customers = 6;
    s.vehicles = 1 + seed % 3;
    s.asymmetric = seed % 2 == 1;
    s.separate_end = seed % 4 < 2;
    s.budget_fraction = 0.25;
    const Problem p = RandomProblem(1000 + seed, s);
    const SolveResult exact = SolveExact(p);
    EXPECT_EQ(exact.status, SolveStatus::kOptimal);
    EXPECT_DOUBLE_EQ(exact.reward, BruteForce(p)) << "seed " << seed;
    std::string why;
    EXPECT_TRUE(CheckSolution(p, exact, &why)) << why;
  }
}

struct Case {
  bool asymmetric;
  int vehicles;
  int customers;
};

// 60 instances: symmetric and asymmetric, 1-3 vehicles, 12-15 customers; the heuristic alone
// (exact path disabled) must reach the DP's optimum.
TEST(Heuristic, ReachesOptimumOnRandomSmallInstances) {
  int checked = 0;
  int with_visits = 0;
  for (int seed = 0; seed < 60; ++seed) {
    RandomSpec s;
    s.asymmetric = seed % 2 == 1;
    s.vehicles = 1 + (seed / 2) % 3;
    s.customers = 12 + (seed / 6) % 4;
    s.separate_end = seed % 5 != 0;
    s.budget_fraction = 0.22 + 0.04 * (seed % 3);
    const Problem p = RandomProblem(seed, s);
    const SolveResult exact = SolveExact(p);
    SolverOptions o;
    o.exact_max_customers = 0;
    o.time_limit_seconds = 0;  // deterministic: iteration and stagnation stops only
    o.max_iterations = 6000;
    o.stagnation_iterations = 1500;
    o.seed = static_cast<std::uint64_t>(seed) + 1;
    const SolveResult heur = Solve(p, o);
    std::string why;
    ASSERT_TRUE(CheckSolution(p, heur, &why)) << "seed " << seed << ": " << why;
    EXPECT_DOUBLE_EQ(heur.reward, exact.reward)
        << "seed " << seed << (s.asymmetric ? " asymmetric" : " symmetric") << " m=" << s.vehicles
        << " k=" << s.customers;
    ++checked;
    with_visits += exact.reward > 0 ? 1 : 0;
  }
  EXPECT_EQ(checked, 60);
  EXPECT_GE(with_visits, 55);  // the instances are not trivial
}

TEST(Heuristic, ReportsOptimalWhenEveryCustomerIsVisited) {
  RandomSpec s;
  s.customers = 15;
  s.budget_fraction = 3.0;  // everything fits
  const Problem p = RandomProblem(7, s);
  SolverOptions o;
  o.exact_max_customers = 0;
  const SolveResult r = Solve(p, o);
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_DOUBLE_EQ(r.reward, r.upper_bound);
}

}  // namespace
}  // namespace waverley::solver
