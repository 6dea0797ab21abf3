// The matrix-instance JSON that `waverley solve INSTANCE.json` reads and POST /v1/solve accepts,
// and the routes JSON both print, in one place so that the CLI and the server give the same
// document for the same input. (solver/ itself knows no JSON.)
#pragma once

#include "waverley/solver/options.hpp"
#include "waverley/solver/problem.hpp"
#include "waverley/solver/result.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace waverley::planner {

// {"start": 0, "end": 0, "rewards": [...], "budgets": [...], "cost": [[...], ...]}: a square
// cost matrix (row = from, diagonal ignored), one reward per node (start/end rewards are
// ignored), one budget per vehicle. Errors are waverley::Error naming the JSON pointer; the text
// is parsed by protocol::parse_json_text, `source` starting its parse errors.
solver::Problem parse_matrix_instance(const std::string& text,
                                      const std::string& source = "instance");

// solver::Solve with the solver's own std::invalid_argument turned into Error(kInvalidField).
solver::SolveResult solve_instance(const solver::Problem& problem,
                                   const solver::SolverOptions& options);

// {"reward": R, "routes": [[node, ...], ...], "seconds": S, "status": "optimal|..."}; integral
// rewards print as integers.
nlohmann::ordered_json to_json(const solver::SolveResult& result);

}  // namespace waverley::planner
