#include "waverley/energy_model/box_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace waverley::energy {
namespace {

constexpr int kN = kMaxBoxQpSize;
// Finite termination holds for SPD H (each step strictly decreases the objective and no working
// set repeats); the cap only guards against round-off cycling on degenerate problems.
constexpr int kMaxIterations = 20 * kN;

// Solves A y = b in place (b becomes y) for an m x m SPD matrix stored row-major in `a` (which is
// overwritten by its Cholesky factor). Plain loops: for m <= 8 this beats any blocked routine and
// keeps everything on the stack.
bool cholesky_solve(double* a, double* b, int m) {
  for (int j = 0; j < m; ++j) {
    double d = a[j * kN + j];
    for (int k = 0; k < j; ++k) d -= a[j * kN + k] * a[j * kN + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a[j * kN + j] = d;
    const double inv = 1.0 / d;
    for (int i = j + 1; i < m; ++i) {
      double s = a[i * kN + j];
      for (int k = 0; k < j; ++k) s -= a[i * kN + k] * a[j * kN + k];
      a[i * kN + j] = s * inv;
    }
  }
  for (int i = 0; i < m; ++i) {  // forward: L z = b
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= a[i * kN + k] * b[k];
    b[i] = s / a[i * kN + i];
  }
  for (int i = m - 1; i >= 0; --i) {  // backward: L' y = z
    double s = b[i];
    for (int k = i + 1; k < m; ++k) s -= a[k * kN + i] * b[k];
    b[i] = s / a[i * kN + i];
  }
  return true;
}

}  // namespace

BoxQpResult solve_box_qp(const QpMatrix& H, const QpVector& g, const QpVector& lo,
                         const QpVector& hi, const QpVector* x0) {
  const int n = static_cast<int>(g.size());
  BoxQpResult result;
  result.x.resize(n);
  if (n == 0) {
    result.converged = true;
    return result;
  }
  double x[kN];
  int state[kN];  // 0 free, -1 at lower bound, +1 at upper bound
  double a[kN * kN];
  double y[kN];
  int free_idx[kN];

  if (x0 != nullptr) {
    for (int i = 0; i < n; ++i) x[i] = std::clamp((*x0)(i), lo(i), hi(i));
  } else {
    // Default start: the unconstrained minimiser projected onto the box. For the allocation QP
    // this is already optimal or one or two active-set changes away.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a[i * kN + j] = H(i, j);
      y[i] = -g(i);
    }
    if (!cholesky_solve(a, y, n)) {
      for (int i = 0; i < n; ++i) y[i] = 0.0;
    }
    for (int i = 0; i < n; ++i) x[i] = std::clamp(y[i], lo(i), hi(i));
  }
  for (int i = 0; i < n; ++i) {
    state[i] = x[i] <= lo(i) ? -1 : (x[i] >= hi(i) ? 1 : 0);
    if (lo(i) == hi(i)) state[i] = -1;
  }

  int iter = 0;
  while (iter < kMaxIterations) {
    ++iter;
    // Equality-constrained minimiser over the free variables with the fixed ones held.
    int m = 0;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) free_idx[m++] = i;
    }
    for (int r = 0; r < m; ++r) {
      const int i = free_idx[r];
      double rhs = -g(i);
      for (int j = 0; j < n; ++j) {
        if (state[j] != 0) rhs -= H(i, j) * x[j];
      }
      y[r] = rhs;
      for (int c = 0; c <= r; ++c) a[r * kN + c] = H(i, free_idx[c]);
    }
    if (m > 0 && !cholesky_solve(a, y, m)) break;  // H not SPD: report non-convergence

    // Ratio test: the first bound met on the way from x to y becomes active.
    double alpha = 1.0;
    int blocking = -1;
    int blocking_side = 0;
    for (int r = 0; r < m; ++r) {
      const int i = free_idx[r];
      const double p = y[r] - x[i];
      if (y[r] < lo(i) && p < 0.0) {
        const double t = (lo(i) - x[i]) / p;
        if (t < alpha) {
          alpha = std::max(t, 0.0);
          blocking = i;
          blocking_side = -1;
        }
      } else if (y[r] > hi(i) && p > 0.0) {
        const double t = (hi(i) - x[i]) / p;
        if (t < alpha) {
          alpha = std::max(t, 0.0);
          blocking = i;
          blocking_side = 1;
        }
      }
    }
    if (blocking >= 0) {
      for (int r = 0; r < m; ++r) {
        const int i = free_idx[r];
        x[i] = std::clamp(x[i] + alpha * (y[r] - x[i]), lo(i), hi(i));
      }
      x[blocking] = blocking_side < 0 ? lo(blocking) : hi(blocking);
      state[blocking] = blocking_side;
      continue;
    }
    for (int r = 0; r < m; ++r) x[free_idx[r]] = y[r];

    // KKT: the gradient of a variable held at its lower bound must be >= 0 (<= 0 at the upper),
    // otherwise releasing it lowers the objective. Release the worst violator.
    double scale = 1.0;
    double worst = 0.0;
    int release = -1;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) continue;
      double grad = g(i);
      for (int j = 0; j < n; ++j) grad += H(i, j) * x[j];
      scale = std::max(scale, std::abs(g(i)) + std::abs(H(i, i) * x[i]));
      if (lo(i) == hi(i)) continue;
      const double multiplier = state[i] < 0 ? grad : -grad;
      if (multiplier < worst) {
        worst = multiplier;
        release = i;
      }
    }
    if (release < 0 || worst > -1e-12 * scale) {
      result.converged = true;
      break;
    }
    state[release] = 0;
  }
  for (int i = 0; i < n; ++i) result.x(i) = x[i];
  result.iterations = iter;
  return result;
}

}  // namespace waverley::energy
