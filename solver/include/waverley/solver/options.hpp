// Options of the TOP solver. Every field has a default that suits a mission of tens of tasks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "waverley/solver/risk.hpp"

namespace waverley::solver {

struct SolverOptions {
  // Wall-clock limit, measured from the first instruction of Solve(); the best solution found so
  // far is returned when it expires. <= 0 means no limit (then an iteration limit must stop it).
  double time_limit_seconds = 2.0;
  std::uint64_t seed = 1;
  // Worker threads; 0 = std::thread::hardware_concurrency(). Each runs its own iterated local
  // search with a seed derived from (seed, thread index); they meet every `epoch_iterations`.
  int threads = 1;
  // Deterministic stops (counted in iterations summed over threads, checked at epoch ends).
  // 0 = unlimited. The answer depends only on (problem, seed, threads) when one of these, and not
  // the time limit, ends the search.
  std::int64_t max_iterations = 0;
  // Stop once the best has not improved for this many iterations; 0 = automatic
  // (grows with the number of customers), < 0 = never.
  std::int64_t stagnation_iterations = 0;
  int epoch_iterations = 64;  // iterations each thread runs between meetings
  // Problems with at most this many reachable customers are solved by the exact subset DP
  // (status kOptimal). 0 disables.
  int exact_max_customers = 10;
  // Warm start (e.g. the remaining plan when replanning): one route per vehicle, nodes between
  // start (and fixed prefix) and end, i.e. without them. Infeasible tails are trimmed.
  std::vector<std::vector<int>> initial_routes;
  RiskOptions risk;

  bool IsValid(std::string* error) const;
};

}  // namespace waverley::solver
