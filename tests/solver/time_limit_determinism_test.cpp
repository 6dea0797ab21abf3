// The time limit holds from the first instruction (within 10 % + 50 ms), and the same seed and
// thread count give the same answer when iteration counts end the search.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "solver_test_util.hpp"
#include "waverley/solver/instance.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

using testing::LoadChao;

// The one timed assertion allowed: behaviour of the time limit, with generous CI slack.
TEST(TimeLimit, IsHonouredOnALargeInstance) {
  const Problem p = LoadChao("p7.4.t");  // 102 nodes, far from converged in 0.3 s
  for (int threads : {1, 2}) {
    SolverOptions o;
    o.time_limit_seconds = 0.3;
    o.stagnation_iterations = -1;
    o.threads = threads;
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult r = Solve(p, o);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
    EXPECT_LE(wall, 0.3 * 1.1 + 0.05) << threads << " thread(s)";
    EXPECT_LE(r.seconds, wall);
    EXPECT_GT(r.reward, 0.0);
    std::string why;
    EXPECT_TRUE(CheckSolution(p, r, &why)) << why;
  }
}

TEST(TimeLimit, TinyLimitStillReturnsAFeasibleAnswer) {
  const Problem p = LoadChao("p4.4.t");
  SolverOptions o;
  o.time_limit_seconds = 1e-4;
  const SolveResult r = Solve(p, o);
  std::string why;
  EXPECT_TRUE(CheckSolution(p, r, &why)) << why;
  EXPECT_LE(r.seconds, 0.05 + 1e-4);
}

std::vector<std::vector<int>> Routes(const SolveResult& r) {
  std::vector<std::vector<int>> out;
  for (const auto& route : r.routes) out.push_back(route.nodes);
  return out;
}

TEST(Determinism, SameSeedAndThreadsSameAnswer) {
  const Problem p = LoadChao("p5.3.m");
  for (int threads : {1, 2}) {
    SolverOptions o;
    o.time_limit_seconds = 0;
    o.max_iterations = 600;
    o.threads = threads;
    o.seed = 17;
    const SolveResult a = Solve(p, o);
    const SolveResult b = Solve(p, o);
    EXPECT_EQ(Routes(a), Routes(b)) << threads << " thread(s)";
    EXPECT_EQ(a.reward, b.reward);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST(Options, InvalidOptionsAndProblemsThrow) {
  const Problem p = LoadChao("p2.2.a");
  SolverOptions o;
  o.threads = -1;
  EXPECT_THROW(Solve(p, o), std::invalid_argument);
  o = {};
  o.time_limit_seconds = 0;
  o.stagnation_iterations = -1;
  EXPECT_THROW(Solve(p, o), std::invalid_argument);  // nothing would stop it
  o = {};
  o.risk.alpha = 1.5;
  EXPECT_THROW(Solve(p, o), std::invalid_argument);
  o = {};
  o.risk.mode = RiskMode::kScenarios;  // no scenario matrix
  EXPECT_THROW(Solve(p, o), std::invalid_argument);
  Problem bad = p;
  bad.vehicles[0].budget = -1.0;
  try {
    Solve(bad, {});
    FAIL() << "negative budget accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicles[0].budget"), std::string::npos) << e.what();
  }
  bad = p;
  bad.cost[5] = std::nan("");
  EXPECT_THROW(Solve(bad, {}), std::invalid_argument);
  bad = p;
  bad.rewards.pop_back();
  EXPECT_THROW(Solve(bad, {}), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::solver
