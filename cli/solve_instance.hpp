// Instance files for `waverley solve`: Chao TOP text (.txt) or a matrix JSON (.json). Errors
// are waverley::Error naming the line (text) or the JSON pointer (matrix).
#pragma once

#include <string>

#include "waverley/solver/problem.hpp"

namespace waverley::cli {

solver::Problem load_solve_instance(const std::string& path);

// {"start": 0, "end": 0, "rewards": [...], "budgets": [...], "cost": [[...], ...]}
solver::Problem parse_matrix_instance(const std::string& text);

}  // namespace waverley::cli
