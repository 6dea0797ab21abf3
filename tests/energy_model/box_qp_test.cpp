// The allocation's box-constrained QP solver against exhaustive enumeration of active sets, and
// the KKT conditions at its answer, on random strictly convex problems.
#include "waverley/energy_model/box_qp.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace waverley::energy {
namespace {

struct RandomQp {
  QpMatrix H;
  QpVector g, lo, hi;
};

RandomQp random_qp(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = u(rng);
  // Condition numbers up to ~1e4 so that the tests also exercise badly scaled problems.
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, 2.0 * (u(rng) + 1.0));
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd q = qr.householderQ();
  RandomQp p;
  p.H = q * d.asDiagonal() * q.transpose();
  p.H = 0.5 * (p.H + p.H.transpose()).eval();
  p.g.resize(n);
  p.lo.resize(n);
  p.hi.resize(n);
  for (int i = 0; i < n; ++i) {
    p.g(i) = 50.0 * u(rng);
    const double centre = u(rng), width = 0.05 + std::abs(u(rng));
    p.lo(i) = centre - width;
    p.hi(i) = centre + width;
  }
  return p;
}

double objective(const RandomQp& p, const QpVector& x) { return 0.5 * x.dot(p.H * x) + p.g.dot(x); }

void expect_kkt(const RandomQp& p, const QpVector& x) {
  const QpVector grad = p.H * x + p.g;
  const double scale = 1e-8 * (1.0 + p.g.cwiseAbs().maxCoeff() + p.H.cwiseAbs().maxCoeff());
  for (int i = 0; i < x.size(); ++i) {
    ASSERT_GE(x(i), p.lo(i));
    ASSERT_LE(x(i), p.hi(i));
    if (x(i) > p.lo(i) && x(i) < p.hi(i)) {
      EXPECT_NEAR(grad(i), 0.0, scale) << "free variable " << i << " has a non-zero gradient";
    } else if (x(i) == p.lo(i)) {
      EXPECT_GE(grad(i), -scale) << "variable " << i << " at its lower bound wants to go lower";
    } else {
      EXPECT_LE(grad(i), scale) << "variable " << i << " at its upper bound wants to go higher";
    }
  }
}

TEST(BoxQp, MatchesBruteForceOnRandomSpdProblems) {
  std::mt19937_64 rng(2020);
  int active_somewhere = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 6;
    const RandomQp p = random_qp(rng, n);
    const BoxQpResult r = solve_box_qp(p.H, p.g, p.lo, p.hi);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    const test::BruteForceResult ref = test::brute_force_box_qp(p.H, p.g, p.lo, p.hi);
    const double tol = 1e-9 * (1.0 + std::abs(ref.objective));
    EXPECT_NEAR(objective(p, r.x), ref.objective, tol) << "trial " << trial;
    // Strict convexity makes the minimiser unique, so the points must agree too.
    EXPECT_LT((r.x - ref.x).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    expect_kkt(p, r.x);
    for (int i = 0; i < n; ++i) active_somewhere += (r.x(i) == p.lo(i) || r.x(i) == p.hi(i));
  }
  EXPECT_GT(active_somewhere, 300) << "the random problems should exercise active bounds";
}

TEST(BoxQp, WarmStartGivesTheSameMinimum) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const RandomQp p = random_qp(rng, 1 + trial % 5);
    QpVector x0(p.g.size());
    for (int i = 0; i < x0.size(); ++i) x0(i) = p.lo(i) + u(rng) * (p.hi(i) - p.lo(i));
    const BoxQpResult cold = solve_box_qp(p.H, p.g, p.lo, p.hi);
    const BoxQpResult warm = solve_box_qp(p.H, p.g, p.lo, p.hi, &x0);
    ASSERT_TRUE(warm.converged);
    EXPECT_LT((cold.x - warm.x).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
  }
}

TEST(BoxQp, FixedVariablesAndUnconstrainedCase) {
  QpMatrix H(2, 2);
  H << 2.0, 0.5, 0.5, 1.0;
  QpVector g(2), lo(2), hi(2);
  g << -1.0, -1.0;
  lo << -10.0, 0.3;
  hi << 10.0, 0.3;  // x1 fixed at 0.3
  const BoxQpResult r = solve_box_qp(H, g, lo, hi);
  EXPECT_TRUE(r.converged);
  EXPECT_DOUBLE_EQ(r.x(1), 0.3);
  EXPECT_NEAR(r.x(0), (1.0 - 0.5 * 0.3) / 2.0, 1e-14);

  hi(1) = 10.0;
  lo(1) = -10.0;
  const BoxQpResult free = solve_box_qp(H, g, lo, hi);
  const Eigen::Vector2d expected = Eigen::Matrix2d(H).ldlt().solve(-Eigen::Vector2d(g));
  EXPECT_LT((Eigen::Vector2d(free.x) - expected).norm(), 1e-12);
}

}  // namespace
}  // namespace waverley::energy
