// `waverley-bench solver-replan`: how long a shoreside replan takes against the initial plan
// (SPEC §3: "a small fraction of the initial planning time"; target <= 10 % and <= 50 ms for 30
// tasks on one core). Random 30-task missions around a home point; the vehicle reports after
// each of the first tasks of its plan, from a point between that task and the next, having used
// the planned energy plus a random overrun. The replan is compared with a cold solve (no warm
// start, full effort) of the same reduced problem.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "bench_commands.hpp"
#include "waverley/solver/replan.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::bench {
namespace {

struct ReplanBenchArgs {
  int tasks = 30;
  int missions = 20;
  double budget = 300.0;  // per vehicle, metres-equivalent in the 100 x 100 square
  std::uint64_t seed = 1;
};

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void RunReplanBench(const ReplanBenchArgs& a) {
  std::mt19937_64 gen(a.seed);
  auto uniform = [&gen](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53;
  };
  std::vector<double> initial_s, replan_s, ratio;
  double reward_warm = 0.0, reward_cold = 0.0;
  int replans = 0;
  for (int k = 0; k < a.missions; ++k) {
    const int n = a.tasks + 1;
    std::vector<double> x(n), y(n), r(n);
    for (int i = 0; i < n; ++i) {
      x[i] = uniform(0, 100);
      y[i] = uniform(0, 100);
      r[i] = i == 0 ? 0.0 : std::floor(uniform(1, 11));
    }
    x[0] = y[0] = 50.0;
    const solver::Problem p = solver::MakeEuclideanProblem(x, y, r, 1, a.budget, 0, 0);
    solver::SolverOptions o;
    o.threads = 1;
    o.time_limit_seconds = 10.0;
    o.exact_max_customers = 0;
    o.seed = a.seed + static_cast<std::uint64_t>(k);
    double t0 = Now();
    const solver::SolveResult plan = solver::Solve(p, o);
    const double t_initial = Now() - t0;
    initial_s.push_back(t_initial);
    const auto& route = plan.routes[0].nodes;
    for (size_t done = 1; done + 2 < route.size() && done <= 4; ++done) {
      solver::ReplanRequest q;
      for (size_t j = 1; j <= done; ++j) q.completed.push_back(route[j]);
      const double lx = 0.5 * (x[route[done]] + x[route[done + 1]]);
      const double ly = 0.5 * (y[route[done]] + y[route[done + 1]]);
      for (int j = 0; j < n; ++j) q.location_cost.push_back(std::hypot(x[j] - lx, y[j] - ly));
      double used = 0.0;
      for (size_t j = 1; j <= done; ++j) used += p.Cost(route[j - 1], route[j]);
      q.energy_consumed = used * uniform(1.0, 1.3) + 0.5 * p.Cost(route[done], route[done + 1]);
      solver::SolverOptions ro;
      ro.threads = 1;
      ro.time_limit_seconds = 1.0;
      t0 = Now();
      const solver::ReplanResult rr = solver::Replan(p, {route}, q, ro);
      const double t_replan = Now() - t0;
      replan_s.push_back(t_replan);
      ratio.push_back(t_replan / t_initial);
      solver::SolverOptions co = o;
      const solver::SolveResult cold = solver::Solve(rr.reduced.problem, co);
      reward_warm += rr.result.reward;
      reward_cold += cold.reward;
      ++replans;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double d : v) s += d;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  auto max = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  std::printf("replan bench: %d missions of %d tasks, %d replans, 1 thread\n", a.missions, a.tasks,
              replans);
  std::printf("initial plan    mean %8.2f ms  max %8.2f ms\n", 1e3 * mean(initial_s),
              1e3 * max(initial_s));
  std::printf("replan          mean %8.2f ms  max %8.2f ms\n", 1e3 * mean(replan_s),
              1e3 * max(replan_s));
  std::printf("replan/initial  mean %8.2f %%   max %8.2f %%\n", 100 * mean(ratio),
              100 * max(ratio));
  std::printf("reward: warm replan %.0f vs cold full solve %.0f (%.2f %%)\n", reward_warm,
              reward_cold, reward_cold > 0 ? 100.0 * reward_warm / reward_cold : 100.0);
}

void AddReplanBench(CLI::App& app) {
  auto a = std::make_shared<ReplanBenchArgs>();
  auto* cmd = app.add_subcommand("solver-replan", "replan time vs initial planning time");
  cmd->add_option("--tasks", a->tasks, "tasks per mission (default 30)");
  cmd->add_option("--missions", a->missions, "random missions (default 20)");
  cmd->add_option("--budget", a->budget, "vehicle budget (default 300)");
  cmd->add_option("--seed", a->seed, "seed (default 1)");
  cmd->callback([a]() { RunReplanBench(*a); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("solver-replan", AddReplanBench);

}  // namespace waverley::bench
