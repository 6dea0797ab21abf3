// Instance files for `waverley solve`: Chao TOP text (.txt) or a matrix JSON (.json). Errors
// are waverley::Error naming the line (text) or the JSON pointer (matrix).
#pragma once

#include <string>

#include "waverley/solver/problem.hpp"

namespace waverley::cli {

// A .json path is read by planner::parse_matrix_instance (the format POST /v1/solve takes too).
solver::Problem load_solve_instance(const std::string& path);

}  // namespace waverley::cli
