// What the power and hull fits share of Ceres: a group of log factors in one parameter block,
// of which a round frees some and holds the rest; one solve's outcome; and the covariance of
// the block. Private to the identification target.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace waverley::energy::identification {

struct SolveReport {
  bool converged = false;  // a usable solution at which Ceres converged
  std::string brief;       // Ceres' BriefReport
};

// Holds the factors of `theta` (N of them, one parameter block) that `free` does not free at
// their current values.
template <std::size_t N>
void hold_fixed_factors(ceres::Problem& problem, double* theta, const std::array<bool, N>& free) {
  std::vector<int> fixed;
  for (std::size_t i = 0; i < N; ++i) {
    if (!free[i]) fixed.push_back(static_cast<int>(i));
  }
  if (fixed.size() == N) {
    problem.SetParameterBlockConstant(theta);
  } else if (!fixed.empty()) {
    problem.SetManifold(theta, new ceres::SubsetManifold(static_cast<int>(N), fixed));
  }
}

// Solves quietly.
inline SolveReport solve_problem(ceres::Solver::Options options, ceres::Problem& problem) {
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return {summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE,
          summary.BriefReport()};
}

// ceres::Covariance of the N factors in `theta`, held ones 0; false when Ceres cannot compute it
// (a rank-deficient Jacobian).
template <int N>
bool factor_covariance(ceres::Problem& problem, const double* theta, Eigen::MatrixXd* out) {
  ceres::Covariance covariance(ceres::Covariance::Options{});
  const std::vector<std::pair<const double*, const double*>> blocks = {{theta, theta}};
  if (!covariance.Compute(blocks, &problem)) return false;
  Eigen::Matrix<double, N, N, Eigen::RowMajor> block;
  if (!covariance.GetCovarianceBlock(theta, theta, block.data())) return false;
  *out = block;
  return true;
}

}  // namespace waverley::energy::identification
