// Every returned route is feasible: on Chao instances (including ones where no vehicle can go
// from start to end), with per-vehicle budgets, own start/end nodes and fixed prefixes.
#include <gtest/gtest.h>

#include <fstream>

#include "solver_test_util.hpp"
#include "waverley/solver/instance.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

using testing::LoadChao;

SolverOptions Quick(std::uint64_t seed = 1) {
  SolverOptions o;
  o.time_limit_seconds = 5.0;  // a safety net only; the iteration limit ends these runs
  o.max_iterations = 400;
  o.seed = seed;
  return o;
}

TEST(Feasibility, ChaoInstancesAcrossSets) {
  for (const char* name : {"p1.2.h", "p2.3.k", "p3.4.p", "p4.2.e", "p5.3.k", "p6.2.d", "p7.4.g"}) {
    const Problem p = LoadChao(name);
    const SolveResult r = Solve(p, Quick());
    std::string why;
    EXPECT_TRUE(CheckSolution(p, r, &why)) << name << ": " << why;
    EXPECT_GT(r.reward, 0.0) << name;
    ASSERT_EQ(r.routes.size(), p.vehicles.size());
    for (const auto& route : r.routes) {
      ASSERT_FALSE(route.nodes.empty());
      EXPECT_LE(route.cost, p.vehicles[0].budget * (1 + 1e-9)) << name;
    }
  }
}

TEST(Feasibility, UnreachableEndGivesEmptyRoutesNotAnError) {
  const Problem p = LoadChao("p4.4.b");  // tmax below the start-end distance
  const SolveResult r = Solve(p, Quick());
  EXPECT_EQ(r.reward, 0.0);
  for (const auto& route : r.routes) EXPECT_TRUE(route.nodes.empty());
  EXPECT_NE(r.status, SolveStatus::kInfeasible);
}

TEST(Feasibility, PerVehicleBudgetsStartsEndsAndPrefixes) {
  testing::RandomSpec s;
  s.customers = 30;
  s.vehicles = 3;
  s.asymmetric = true;
  Problem p = testing::RandomProblem(42, s);
  p.vehicles[1].start = 5;  // a vehicle that starts elsewhere and ends at home
  p.vehicles[1].end = 0;
  p.vehicles[2].fixed_prefix = {7, 9};
  p.vehicles[2].budget = 220.0;
  const SolveResult r = Solve(p, Quick(3));
  std::string why;
  ASSERT_TRUE(CheckSolution(p, r, &why)) << why;
  EXPECT_EQ(r.routes[1].nodes.front(), 5);
  EXPECT_EQ(r.routes[1].nodes.back(), 0);
  ASSERT_GE(r.routes[2].nodes.size(), 4u);
  EXPECT_EQ(r.routes[2].nodes[1], 7);
  EXPECT_EQ(r.routes[2].nodes[2], 9);
  for (size_t v = 0; v < r.routes.size(); ++v) {
    EXPECT_LE(r.routes[v].cost, p.vehicles[v].budget * (1 + 1e-9));
  }
}

TEST(Feasibility, PrefixThatCannotBeCompletedIsInfeasibleStatus) {
  testing::RandomSpec s;
  s.customers = 20;
  Problem p = testing::RandomProblem(5, s);
  p.vehicles[0].fixed_prefix = {3};
  p.vehicles[0].budget = 1.0;  // cannot even reach node 3
  const SolveResult r = Solve(p, Quick());
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.routes[0].nodes.empty());
  std::string why;
  EXPECT_TRUE(CheckSolution(p, r, &why)) << why;
}

TEST(Feasibility, WarmStartIsTrimmedToTheBudget) {
  testing::RandomSpec s;
  s.customers = 25;
  s.vehicles = 1;
  const Problem p = testing::RandomProblem(9, s);
  SolverOptions o = Quick();
  o.initial_routes = {
      {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 99, 0}};
  const SolveResult r = Solve(p, o);
  std::string why;
  EXPECT_TRUE(CheckSolution(p, r, &why)) << why;
}

}  // namespace
}  // namespace waverley::solver
