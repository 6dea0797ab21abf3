// Risk modes: the chance-constrained modes never return a route above alpha, and every route
// reports both the Gaussian and the empirical exceedance.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "solver_test_util.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

// Scenario s scales every leg by one common factor (vehicle model / weather of that scenario)
// and adds a small independent jitter: strongly correlated legs, the case where the Gaussian
// sum of independent legs is optimistic.
std::shared_ptr<ScenarioMatrix> Scenarios(const Problem& p, int ns, std::uint64_t seed) {
  testing::TestRng rng(seed);
  const int n = p.num_nodes;
  std::vector<double> common(ns);
  for (auto& c : common) c = 0.8 + 0.5 * rng.Uniform(0, 1) * rng.Uniform(0, 1);  // skewed
  std::vector<float> samples(static_cast<size_t>(n) * n * ns, 0.0f);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int s = 0; s < ns; ++s) {
        samples[(static_cast<size_t>(i) * n + j) * ns + s] =
            static_cast<float>(p.Cost(i, j) * common[s] * rng.Uniform(0.95, 1.05));
      }
    }
  }
  return std::make_shared<ScenarioMatrix>(n, ns, std::move(samples));
}

Problem RiskProblem(std::uint64_t seed) {
  testing::RandomSpec s;
  s.customers = 25;
  s.vehicles = 2;
  s.budget_fraction = 0.5;
  Problem p = testing::RandomProblem(seed, s);
  p.scenarios = Scenarios(p, 400, seed + 99);
  p.cost = p.scenarios->Means();  // plan on the scenario means
  return p;
}

SolverOptions Options(RiskMode mode, double alpha) {
  SolverOptions o;
  o.time_limit_seconds = 10;
  o.max_iterations = 300;
  o.risk.mode = mode;
  o.risk.alpha = alpha;
  return o;
}

TEST(Risk, ScenarioModeNeverExceedsAlpha) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (double alpha : {0.02, 0.1, 0.3}) {
      const Problem p = RiskProblem(seed);
      const SolveResult r = Solve(p, Options(RiskMode::kScenarios, alpha));
      std::string why;
      ASSERT_TRUE(CheckSolution(p, r, &why)) << why;
      for (size_t v = 0; v < r.routes.size(); ++v) {
        const auto& route = r.routes[v];
        ASSERT_TRUE(route.has_risk);
        if (route.nodes.empty()) continue;
        const RouteRisk check = EvaluateRouteRisk(*p.scenarios, route.nodes, p.vehicles[v].budget);
        EXPECT_LE(check.p_exceed_scenarios, alpha + 1e-12) << "seed " << seed << " route " << v;
        EXPECT_DOUBLE_EQ(check.p_exceed_scenarios, route.risk.p_exceed_scenarios);
      }
      EXPECT_GT(r.reward, 0.0);
    }
  }
}

TEST(Risk, GaussianModeKeepsMeanPlusZSigmaWithinBudget) {
  const Problem p = RiskProblem(4);
  SolverOptions o = Options(RiskMode::kGaussian, 0.05);
  const SolveResult r = Solve(p, o);
  const double z = o.risk.EffectiveZ();
  EXPECT_NEAR(z, 1.6448536269514722, 1e-8);
  for (size_t v = 0; v < r.routes.size(); ++v) {
    if (r.routes[v].nodes.empty()) continue;
    const auto& risk = r.routes[v].risk;
    EXPECT_LE(risk.mean + z * risk.stddev, p.vehicles[v].budget * (1 + 1e-9));
    EXPECT_LE(risk.p_exceed_gaussian, 0.05 + 1e-9);
  }
}

TEST(Risk, ExpectedModeReportsBothFiguresAndCollectsAtLeastAsMuch) {
  const Problem p = RiskProblem(5);
  const SolveResult expected = Solve(p, Options(RiskMode::kExpected, 0.05));
  const SolveResult safe = Solve(p, Options(RiskMode::kScenarios, 0.05));
  EXPECT_GE(expected.reward, safe.reward);
  double worst_scenario = 0.0;
  for (const auto& route : expected.routes) {
    ASSERT_TRUE(route.has_risk);
    EXPECT_GE(route.risk.p_exceed_gaussian, 0.0);
    EXPECT_LE(route.risk.p_exceed_gaussian, 1.0);
    worst_scenario = std::max(worst_scenario, route.risk.p_exceed_scenarios);
  }
  // Planning on means fills the budget: some route runs out in a sizeable share of scenarios.
  EXPECT_GT(worst_scenario, 0.05);
}

TEST(Risk, RouteRiskOnAKnownRoute) {
  // Two legs, 4 scenarios: sums 10, 12, 14, 20 against budget 13 -> 2 of 4 exceed.
  std::vector<float> s(3 * 3 * 4, 0.0f);
  auto set = [&](int i, int j, std::vector<float> v) {
    for (int k = 0; k < 4; ++k) s[(static_cast<size_t>(i) * 3 + j) * 4 + k] = v[k];
  };
  set(0, 1, {4, 5, 6, 10});
  set(1, 2, {6, 7, 8, 10});
  const ScenarioMatrix m(3, 4, s);
  const RouteRisk r = EvaluateRouteRisk(m, {0, 1, 2}, 13.0);
  EXPECT_DOUBLE_EQ(r.mean, 14.0);
  EXPECT_DOUBLE_EQ(r.p_exceed_scenarios, 0.5);
  EXPECT_GT(r.p_exceed_gaussian, 0.5);  // mean above budget
  RiskOptions ro;
  ro.mode = RiskMode::kScenarios;
  ro.alpha = 0.5;
  EXPECT_TRUE(RouteSatisfiesRisk(m, ro, {0, 1, 2}, 13.0));
  ro.alpha = 0.49;
  EXPECT_FALSE(RouteSatisfiesRisk(m, ro, {0, 1, 2}, 13.0));
  // A non-owning view over the same floats gives the same figures.
  const ScenarioMatrix view = ScenarioMatrix::View(3, 4, s.data());
  EXPECT_DOUBLE_EQ(EvaluateRouteRisk(view, {0, 1, 2}, 13.0).p_exceed_scenarios, 0.5);
}

TEST(Risk, NormalQuantile) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-9);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167813, 1e-9);
  EXPECT_NEAR(NormalSurvival(NormalQuantile(0.9)), 0.1, 1e-12);
}

}  // namespace
}  // namespace waverley::solver
