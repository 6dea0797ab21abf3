// Entry points of the TOP solver.
#pragma once

#include "waverley/solver/options.hpp"
#include "waverley/solver/problem.hpp"
#include "waverley/solver/result.hpp"

namespace waverley::solver {

// Multi-threaded iterated local search (see docs/solver.md). Throws std::invalid_argument when
// the problem or the options are not valid.
SolveResult Solve(const Problem& problem, const SolverOptions& options = {});

// Exact optimum by subset dynamic programming (Held-Karp per vehicle, then a subset partition
// over vehicles): O(2^k k^2 + m 3^k) for k reachable customers. Only the expected-cost model
// (no risk constraint). Throws std::invalid_argument when k > max_customers.
SolveResult SolveExact(const Problem& problem, int max_customers = 18);

}  // namespace waverley::solver
