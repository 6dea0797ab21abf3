// Solve(): validation, the exact path for small problems, otherwise the threads of the iterated
// local search meeting at a barrier every epoch. Stop decisions are taken only at the barrier,
// from iteration counts, so that with an iteration or stagnation stop the answer depends only
// on (problem, seed, threads); the time limit is the outer stop that may cut an epoch short.
#include <algorithm>
#include <barrier>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "deadline.hpp"
#include "elite_pool.hpp"
#include "exact.hpp"
#include "model.hpp"
#include "result_builder.hpp"
#include "waverley/core/random.hpp"
#include "waverley/core/threads.hpp"
#include "waverley/solver/solver.hpp"
#include "worker.hpp"

namespace waverley::solver {
namespace {

// Odd 64-bit multiplier (from the xoshiro authors' LXM constants) spreading the worker index
// over all bits before splitmix64, so that consecutive workers get unrelated streams.
constexpr std::uint64_t kWorkerSeedMultiplier = 0xD1B54A32D192ED03ULL;

std::uint64_t WorkerSeed(std::uint64_t seed, int index) {
  std::uint64_t s = seed ^ (kWorkerSeedMultiplier * (static_cast<std::uint64_t>(index) + 1));
  return core::splitmix64(s);
}

// Automatic stagnation stop: max(kMinAutoStagnation, kAutoStagnationPerCustomer * customers)
// iterations without improvement. Small instances converge fast but are cheap to iterate on:
// 2000 stopped p1.3.o 4.7 % short; larger instances need proportionally longer between
// improvements.
constexpr std::int64_t kMinAutoStagnation = 10000;
constexpr std::int64_t kAutoStagnationPerCustomer = 300;

std::int64_t AutoStagnation(int customers) {
  return std::max<std::int64_t>(kMinAutoStagnation,
                                kAutoStagnationPerCustomer * static_cast<std::int64_t>(customers));
}

void Validate(const Problem& problem, const SolverOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (!problem.IsValid(&why)) throw std::invalid_argument(why);
  if (options.risk.mode != RiskMode::kExpected && problem.scenarios == nullptr) {
    throw std::invalid_argument(std::string("risk.mode: '") + RiskModeName(options.risk.mode) +
                                "' needs a scenario matrix (problem.scenarios)");
  }
}

}  // namespace

SolveResult Solve(const Problem& problem, const SolverOptions& options) {
  const auto started = internal::Deadline::Clock::now();
  internal::Deadline deadline(started, options.time_limit_seconds);
  Validate(problem, options);
  internal::Model model(problem, options.risk);
  const int k = static_cast<int>(model.customers().size());
  const int threads = core::resolve_threads(options.threads);

  if (!model.has_risk() && k <= options.exact_max_customers) {
    internal::Tour tour = internal::ExactTour(model);
    SolveResult r = internal::BuildResult(model, tour, deadline.Elapsed());
    r.status = model.infeasible() ? SolveStatus::kInfeasible : SolveStatus::kOptimal;
    r.threads = 1;
    return r;
  }

  const std::vector<std::vector<int>>* warm =
      options.initial_routes.empty() ? nullptr : &options.initial_routes;
  std::vector<std::unique_ptr<internal::Worker>> workers;
  for (int w = 0; w < threads; ++w) {
    workers.push_back(
        std::make_unique<internal::Worker>(model, deadline, WorkerSeed(options.seed, w), w, warm));
  }
  const std::int64_t stagnation =
      options.stagnation_iterations == 0 ? AutoStagnation(k) : options.stagnation_iterations;
  internal::ElitePool shared;
  internal::Tour best(model);
  std::int64_t total_iterations = 0;
  std::int64_t last_improvement = 0;
  bool stop = false;
  bool time_stopped = false;
  auto meet = [&]() noexcept {
    total_iterations = 0;
    for (int w = 0; w < threads; ++w) {
      const auto& worker = *workers[w];
      total_iterations += worker.iterations();
      for (const auto& t : worker.elite().tours()) shared.Offer(t);
      if (worker.best().BetterThan(best)) {
        best = worker.best();
        last_improvement = total_iterations;
      }
    }
    const bool at_bound = !internal::RewardGreater(model.UpperBound(), best.reward) && k > 0;
    if (deadline.Expired()) {
      stop = true;
      time_stopped = !at_bound;
    }
    if (at_bound || k == 0) stop = true;
    if (options.max_iterations > 0 && total_iterations >= options.max_iterations) stop = true;
    if (stagnation > 0 && total_iterations - last_improvement >= stagnation) stop = true;
  };
  std::barrier barrier(threads, meet);
  auto run = [&](int w) {
    while (true) {
      workers[w]->RunEpoch(options.epoch_iterations, shared);
      barrier.arrive_and_wait();
      if (stop) break;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();

  SolveResult r = internal::BuildResult(model, best, deadline.Elapsed());
  r.iterations = total_iterations;
  r.threads = threads;
  if (model.infeasible()) {
    r.status = SolveStatus::kInfeasible;
  } else if (!internal::RewardGreater(model.UpperBound(), best.reward)) {
    r.status = SolveStatus::kOptimal;
  } else {
    r.status = time_stopped ? SolveStatus::kTimeLimit : SolveStatus::kFeasible;
  }
  return r;
}

SolveResult SolveExact(const Problem& problem, int max_customers) {
  const auto started = internal::Deadline::Clock::now();
  std::string why;
  if (!problem.IsValid(&why)) throw std::invalid_argument(why);
  if (max_customers > internal::kMaxExactCustomers) {
    throw std::invalid_argument("max_customers: at most " +
                                std::to_string(internal::kMaxExactCustomers));
  }
  internal::Model model(problem, RiskOptions{});
  const int k = static_cast<int>(model.customers().size());
  if (k > max_customers) {
    throw std::invalid_argument(
        "exact solver: " + std::to_string(k) +
        " reachable customers, more than max_customers = " + std::to_string(max_customers));
  }
  internal::Tour tour = internal::ExactTour(model);
  internal::Deadline clock(started, 0.0);
  SolveResult r = internal::BuildResult(model, tour, clock.Elapsed());
  r.status = model.infeasible() ? SolveStatus::kInfeasible : SolveStatus::kOptimal;
  return r;
}

}  // namespace waverley::solver
