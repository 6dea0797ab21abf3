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
// A held variable's multiplier counts as negative (release it) only beyond this share of the
// gradient's scale; smaller values are round-off at the optimum.
constexpr double kKktRelTol = 1e-12;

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

// The solver's working state on the stack (no heap: it runs at the control rate onboard).
struct ActiveSet {
  int n = 0;
  double x[kN];
  int state[kN];  // 0 free, -1 at lower bound, +1 at upper bound
  double a[kN * kN];
  double y[kN];
  int free_idx[kN];
  int m = 0;  // free variables, listed in free_idx
};

// The start: x0 clamped to the box, or by default the unconstrained minimiser projected onto
// the box (for the allocation QP already optimal or one or two active-set changes away); then
// every variable on a bound (or in a zero-width box) starts held there.
void start(const QpMatrix& H, const QpVector& g, const QpVector& lo, const QpVector& hi,
           const QpVector* x0, ActiveSet* s) {
  const int n = s->n;
  if (x0 != nullptr) {
    for (int i = 0; i < n; ++i) s->x[i] = std::clamp((*x0)(i), lo(i), hi(i));
  } else {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) s->a[i * kN + j] = H(i, j);
      s->y[i] = -g(i);
    }
    if (!cholesky_solve(s->a, s->y, n)) {
      for (int i = 0; i < n; ++i) s->y[i] = 0.0;
    }
    for (int i = 0; i < n; ++i) s->x[i] = std::clamp(s->y[i], lo(i), hi(i));
  }
  for (int i = 0; i < n; ++i) {
    s->state[i] = s->x[i] <= lo(i) ? -1 : (s->x[i] >= hi(i) ? 1 : 0);
    if (lo(i) == hi(i)) s->state[i] = -1;
  }
}

// The equality-constrained minimiser over the free variables with the held ones fixed, into
// s->y[0 .. m). False when H is not SPD on the free set.
bool free_minimiser(const QpMatrix& H, const QpVector& g, ActiveSet* s) {
  const int n = s->n;
  s->m = 0;
  for (int i = 0; i < n; ++i) {
    if (s->state[i] == 0) s->free_idx[s->m++] = i;
  }
  for (int r = 0; r < s->m; ++r) {
    const int i = s->free_idx[r];
    double rhs = -g(i);
    for (int j = 0; j < n; ++j) {
      if (s->state[j] != 0) rhs -= H(i, j) * s->x[j];
    }
    s->y[r] = rhs;
    for (int c = 0; c <= r; ++c) s->a[r * kN + c] = H(i, s->free_idx[c]);
  }
  return s->m == 0 || cholesky_solve(s->a, s->y, s->m);
}

// The first bound met on the way from x to y, if any.
struct Blocking {
  double alpha = 1.0;  // step fraction to it
  int index = -1;
  int side = 0;  // -1 lower, +1 upper
};

Blocking ratio_test(const QpVector& lo, const QpVector& hi, const ActiveSet& s) {
  Blocking b;
  for (int r = 0; r < s.m; ++r) {
    const int i = s.free_idx[r];
    const double p = s.y[r] - s.x[i];
    if (s.y[r] < lo(i) && p < 0.0) {
      const double t = (lo(i) - s.x[i]) / p;
      if (t < b.alpha) b = {std::max(t, 0.0), i, -1};
    } else if (s.y[r] > hi(i) && p > 0.0) {
      const double t = (hi(i) - s.x[i]) / p;
      if (t < b.alpha) b = {std::max(t, 0.0), i, 1};
    }
  }
  return b;
}

// Steps toward y up to the blocking bound, which becomes active.
void step_to(const QpVector& lo, const QpVector& hi, const Blocking& b, ActiveSet* s) {
  for (int r = 0; r < s->m; ++r) {
    const int i = s->free_idx[r];
    s->x[i] = std::clamp(s->x[i] + b.alpha * (s->y[r] - s->x[i]), lo(i), hi(i));
  }
  s->x[b.index] = b.side < 0 ? lo(b.index) : hi(b.index);
  s->state[b.index] = b.side;
}

// KKT: the gradient of a variable held at its lower bound must be >= 0 (<= 0 at the upper),
// otherwise releasing it lowers the objective. Returns the worst violator, or -1 at the optimum
// (violations within a relative 1e-12 of the gradient's scale are round-off).
int worst_violator(const QpMatrix& H, const QpVector& g, const QpVector& lo, const QpVector& hi,
                   const ActiveSet& s) {
  double scale = 1.0;
  double worst = 0.0;
  int release = -1;
  for (int i = 0; i < s.n; ++i) {
    if (s.state[i] == 0) continue;
    double grad = g(i);
    for (int j = 0; j < s.n; ++j) grad += H(i, j) * s.x[j];
    scale = std::max(scale, std::abs(g(i)) + std::abs(H(i, i) * s.x[i]));
    if (lo(i) == hi(i)) continue;
    const double multiplier = s.state[i] < 0 ? grad : -grad;
    if (multiplier < worst) {
      worst = multiplier;
      release = i;
    }
  }
  if (release < 0 || worst > -kKktRelTol * scale) return -1;
  return release;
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
  ActiveSet s;
  s.n = n;
  start(H, g, lo, hi, x0, &s);
  int iter = 0;
  while (iter < kMaxIterations) {
    ++iter;
    if (!free_minimiser(H, g, &s)) break;  // H not SPD: report non-convergence
    const Blocking b = ratio_test(lo, hi, s);
    if (b.index >= 0) {
      step_to(lo, hi, b, &s);
      continue;
    }
    for (int r = 0; r < s.m; ++r) s.x[s.free_idx[r]] = s.y[r];
    const int release = worst_violator(H, g, lo, hi, s);
    if (release < 0) {
      result.converged = true;
      break;
    }
    s.state[release] = 0;
  }
  for (int i = 0; i < n; ++i) result.x(i) = s.x[i];
  result.iterations = iter;
  return result;
}

}  // namespace waverley::energy
