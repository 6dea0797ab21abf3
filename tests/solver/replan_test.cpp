// Replan: the reduced problem drops completed and skipped tasks, starts at the reported
// location, gets the remaining budget, and is warm-started from the remaining sequence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "solver_test_util.hpp"
#include "waverley/solver/replan.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

struct Mission {
  Problem problem;
  std::vector<double> x, y;
  SolveResult plan;
  std::vector<std::vector<int>> routes;
};

// 30 tasks around a home at node 0 (start = end).
Mission MakeMission(int vehicles) {
  Mission m;
  testing::TestRng rng(31);
  const int n = 31;
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    m.x.push_back(rng.Uniform(0, 100));
    m.y.push_back(rng.Uniform(0, 100));
    r[i] = i == 0 ? 0 : rng.Int(1, 10);
  }
  m.problem = MakeEuclideanProblem(m.x, m.y, r, vehicles, 250.0, 0, 0);
  SolverOptions o;
  o.max_iterations = 500;
  m.plan = Solve(m.problem, o);
  for (const auto& route : m.plan.routes) m.routes.push_back(route.nodes);
  return m;
}

std::vector<double> CostsFrom(const Mission& m, double lx, double ly) {
  std::vector<double> c;
  for (size_t j = 0; j < m.x.size(); ++j) c.push_back(std::hypot(m.x[j] - lx, m.y[j] - ly));
  return c;
}

TEST(Replan, DropsDoneAndSkippedAndStartsAtTheLocation) {
  const Mission m = MakeMission(1);
  const auto& route = m.routes[0];
  ASSERT_GE(route.size(), 8u);
  ReplanRequest q;
  q.completed = {route[1], route[2], route[3]};
  q.skipped = {route[4]};
  // Between task 3 and task 5.
  const double lx = 0.5 * (m.x[route[3]] + m.x[route[5]]);
  const double ly = 0.5 * (m.y[route[3]] + m.y[route[5]]);
  q.location_cost = CostsFrom(m, lx, ly);
  q.energy_consumed = 0.4 * m.plan.routes[0].cost;
  SolverOptions o;
  o.threads = 1;
  const ReplanResult rr = Replan(m.problem, m.routes, q, o);
  const auto& reduced = rr.reduced;
  // Done and skipped tasks are gone from the reduced problem.
  std::set<int> kept(reduced.to_original.begin(), reduced.to_original.end());
  for (int i : q.completed) EXPECT_FALSE(kept.count(i)) << i;
  for (int i : q.skipped) EXPECT_FALSE(kept.count(i)) << i;
  EXPECT_EQ(reduced.problem.num_nodes, 2 + 30 - 4);  // L, home and the 26 other tasks
  EXPECT_EQ(reduced.to_original[0], ReplanProblem::kLocation);
  EXPECT_DOUBLE_EQ(reduced.budget, m.plan.routes[0].cost - q.energy_consumed);
  // Warm start = the rest of the old route, in order.
  std::vector<int> rest;
  for (size_t k = 5; k + 1 < route.size(); ++k) rest.push_back(route[k]);
  std::vector<int> warm;
  for (int a : reduced.warm_start) warm.push_back(reduced.to_original[a]);
  EXPECT_EQ(warm, rest);
  // The new route starts at L, ends at home, avoids done/skipped, fits the remaining budget.
  const auto& out = rr.route_original;
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out.front(), ReplanProblem::kLocation);
  EXPECT_EQ(out.back(), 0);
  for (int i : out) {
    EXPECT_TRUE(std::find(q.completed.begin(), q.completed.end(), i) == q.completed.end());
    EXPECT_TRUE(std::find(q.skipped.begin(), q.skipped.end(), i) == q.skipped.end());
  }
  std::string why;
  EXPECT_TRUE(CheckSolution(reduced.problem, rr.result, &why)) << why;
  // Warm-started from the remaining plan, the new one collects at least its feasible part.
  EXPECT_GT(rr.result.reward, 0.0);
}

TEST(Replan, BatteryModeAndExistingNodeLocationAndOtherVehicles) {
  const Mission m = MakeMission(2);
  const auto& r0 = m.routes[0];
  ASSERT_GE(r0.size(), 4u);
  ReplanRequest q;
  q.vehicle = 0;
  q.completed = {r0[1]};
  q.location_node = r0[1];  // at the task just completed
  q.energy_consumed = 30.0;
  q.budget_mode = ReplanBudget::kBatteryMinusReserve;
  q.battery_capacity = 200.0;
  q.reserve = 20.0;
  const ReplanResult rr = Replan(m.problem, m.routes, q, SolverOptions{});
  EXPECT_DOUBLE_EQ(rr.reduced.budget, 150.0);
  EXPECT_EQ(rr.route_original.front(), r0[1]);
  EXPECT_EQ(rr.route_original.back(), 0);
  // The other vehicle's tasks stay its own.
  std::set<int> other(m.routes[1].begin() + 1, m.routes[1].end() - 1);
  for (int i : rr.reduced.to_original) EXPECT_FALSE(other.count(i)) << i;
}

TEST(Replan, BadRequestsThrowNamingTheField) {
  const Mission m = MakeMission(1);
  ReplanRequest q;
  q.location_cost = {1.0, 2.0};  // wrong size
  try {
    BuildReplanProblem(m.problem, m.routes, q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("location_cost"), std::string::npos) << e.what();
  }
  q.location_node = 0;
  q.completed = {99};
  EXPECT_THROW(BuildReplanProblem(m.problem, m.routes, q), std::invalid_argument);
  q.completed = {};
  q.vehicle = 3;
  EXPECT_THROW(BuildReplanProblem(m.problem, m.routes, q), std::invalid_argument);
}

TEST(Replan, NoEnergyLeftMeansGoHomeOrStay) {
  const Mission m = MakeMission(1);
  ReplanRequest q;
  q.location_node = m.routes[0][2];
  q.completed = {m.routes[0][1], m.routes[0][2]};
  q.energy_consumed = 1e9;
  const ReplanResult rr = Replan(m.problem, m.routes, q, SolverOptions{});
  EXPECT_EQ(rr.reduced.budget, 0.0);
  EXPECT_EQ(rr.result.reward, 0.0);
  EXPECT_TRUE(rr.route_original.empty());  // cannot even reach home: empty route
}

}  // namespace
}  // namespace waverley::solver
