// Small dense convex QP with box constraints, solved exactly by a primal active-set method:
//   minimise 0.5 x'Hx + g'x  subject to  lo <= x <= hi,  H symmetric positive definite.
// Sized for thrust allocation (a handful of variables at 20 Hz onboard): no heap allocation for
// up to kMaxBoxQpSize variables.
#pragma once

#include <Eigen/Core>

namespace waverley::energy {

inline constexpr int kMaxBoxQpSize = 8;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBoxQpSize, 1>;
using QpMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBoxQpSize, kMaxBoxQpSize>;

struct BoxQpResult {
  QpVector x;
  int iterations = 0;
  bool converged = false;  // false only if the iteration cap was hit (does not happen for SPD H)
};

// `x0`, if given, warm-starts the active set (must lie within the box).
BoxQpResult solve_box_qp(const QpMatrix& H, const QpVector& g, const QpVector& lo,
                         const QpVector& hi, const QpVector* x0 = nullptr);

}  // namespace waverley::energy
