// Options of the TOP solver. Every field has a default that suits a mission of tens of tasks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "waverley/solver/risk.hpp"

namespace waverley::solver {

struct SolverOptions {
  // Wall-clock limit, measured from the first instruction of Solve(); the best solution found so
  // far is returned when it expires. <= 0 means no limit (then an iteration or stagnation limit
  // must stop it).
  double time_limit_seconds = 2.0;
  std::uint64_t seed = 1;
  // Worker threads; 0 = std::thread::hardware_concurrency(). Each runs its own iterated local
  // search with a seed derived from (seed, thread index); they share an elite pool every
  // `epoch_iterations` iterations, at a barrier, in thread order.
  int threads = 1;
  // Deterministic stops (iterations summed over threads, checked at epoch ends). 0 = unlimited.
  // The answer depends only on (problem, options) when one of these, and not the time limit,
  // ends the search.
  std::int64_t max_iterations = 0;
  // Stop once the best has not improved for this many iterations (summed over threads);
  // 0 = automatic (grows with the number of customers), < 0 = never.
  std::int64_t stagnation_iterations = 0;
  int epoch_iterations = 50;  // iterations each thread runs between meetings (> 0)
  // Problems with at most this many reachable customers are solved by the exact subset DP
  // (status kOptimal) when no risk constraint is active. 0 disables.
  int exact_max_customers = 12;
  // Warm start (e.g. the remaining plan when replanning): one list per vehicle, the customers
  // between start (and fixed prefix) and end. Unknown, repeated or infeasible entries are dropped.
  std::vector<std::vector<int>> initial_routes;
  RiskOptions risk;

  bool IsValid(std::string* error) const;
};

}  // namespace waverley::solver
