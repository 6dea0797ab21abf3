// Entry points of the TOP solver.
#pragma once

#include "waverley/solver/options.hpp"
#include "waverley/solver/problem.hpp"
#include "waverley/solver/result.hpp"

namespace waverley::solver {

// Multi-threaded iterated local search (see docs/solver.md). Throws std::invalid_argument when
// the problem or the options are not valid; everything else is reported in the result's status.
SolveResult Solve(const Problem& problem, const SolverOptions& options = {});

// Exact optimum by subset dynamic programming (Held-Karp per vehicle, then a subset partition
// over vehicles): O(2^k k^2 + m 3^k) for k reachable customers. Expected-cost model only (risk
// options are ignored). Throws std::invalid_argument when k > max_customers or the problem is
// not valid.
SolveResult SolveExact(const Problem& problem, int max_customers = 18);

// Independent check of a result against a problem: every route starts at its vehicle's start,
// follows the fixed prefix, ends at its end, visits customers at most once overall and costs at
// most budget * (1 + rel_tol). Empty routes are allowed. Names the first violation in *error.
bool CheckSolution(const Problem& problem, const SolveResult& result, std::string* error,
                   double rel_tol = 1e-9);

}  // namespace waverley::solver
