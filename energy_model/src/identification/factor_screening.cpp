#include "factor_screening.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <sstream>

namespace waverley::energy::identification {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string format(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x;
  return out.str();
}

}  // namespace

Eigen::MatrixXd restricted_inverse(const Eigen::MatrixXd& information,
                                   const std::vector<bool>& keep) {
  const auto n = information.rows();
  std::vector<Eigen::Index> index;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (keep[static_cast<std::size_t>(i)]) index.push_back(i);
  }
  const auto m = static_cast<Eigen::Index>(index.size());
  if (m == 0) return Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd sub(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) sub(i, j) = information(index[i], index[j]);
  }
  // Scaled to unit diagonal so that the rank test compares directions, not units; a direction
  // with almost no information gets an infinite variance rather than a huge finite one.
  Eigen::VectorXd scale = sub.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!(scale(i) > 0.0)) scale(i) = 1.0;
  }
  const Eigen::MatrixXd scaled =
      scale.cwiseInverse().asDiagonal() * sub * scale.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(m, m);
  const double largest = m > 0 ? eigen.eigenvalues().maxCoeff() : 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double lambda = eigen.eigenvalues()(k);
    const Eigen::VectorXd v = eigen.eigenvectors().col(k);
    if (lambda > 1e-10 * largest && lambda > 0.0) {
      inverse += v * v.transpose() / lambda;
    } else {
      // No information along v: every factor with weight in it gets an infinite variance.
      for (Eigen::Index i = 0; i < m; ++i) {
        if (std::abs(v(i)) > 1e-6) inverse(i, i) = kInfinity;
      }
    }
  }
  inverse = scale.cwiseInverse().asDiagonal() * inverse * scale.cwiseInverse().asDiagonal();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) out(index[i], index[j]) = inverse(i, j);
  }
  return out;
}

FactorScreen screen_factors(const Eigen::MatrixXd& information,
                            const std::vector<FactorInfo>& factors, double ratio) {
  const std::size_t n = factors.size();
  FactorScreen s;
  s.identified.assign(n, false);
  s.sigma.assign(n, kInfinity);
  s.reason.assign(n, "");
  double largest_diagonal = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    largest_diagonal = std::max(
        largest_diagonal, information(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const FactorInfo& f = factors[i];
    const double diagonal = information(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
    if (!f.candidate) {
      s.reason[i] = f.excluded_reason;
    } else if (!(diagonal > 1e-12 * largest_diagonal) || !(diagonal > 0.0)) {
      s.reason[i] = "not excited: the logs carry no information on it (no " + f.excited_by + ")";
    } else {
      s.identified[i] = true;
    }
  }
  for (;;) {
    const Eigen::MatrixXd covariance = restricted_inverse(information, s.identified);
    std::size_t worst = n;
    double worst_excess = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.identified[i]) continue;
      const auto ii = static_cast<Eigen::Index>(i);
      s.sigma[i] = std::sqrt(std::max(0.0, covariance(ii, ii)));
      const double allowed = ratio * factors[i].prior_sigma;
      const double excess = allowed > 0.0 ? s.sigma[i] / allowed : kInfinity;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = i;
      }
    }
    if (worst == n) break;
    s.identified[worst] = false;
    const FactorInfo& f = factors[worst];
    std::string reason;
    if (std::isinf(s.sigma[worst])) {
      reason = "not identifiable: the logs cannot tell it apart from the other parameters (" +
               f.excited_by + " too uniform)";
    } else {
      reason = "weakly excited: the data give sigma " + format(s.sigma[worst]) +
               " (log), not below " + format(ratio) + " x the prior's " + format(f.prior_sigma) +
               " (more " + f.excited_by + " in the logs would help)";
    }
    // The factor it is most confounded with, when the correlation says more than the sigma.
    const auto w = static_cast<Eigen::Index>(worst);
    double strongest = 0.0;
    std::size_t partner = n;
    for (std::size_t j = 0; j < n; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      if (j == worst || !s.identified[j] || !std::isfinite(covariance(w, w))) continue;
      const double rho = covariance(w, jj) / std::sqrt(covariance(w, w) * covariance(jj, jj));
      if (std::abs(rho) > std::abs(strongest)) {
        strongest = rho;
        partner = j;
      }
    }
    if (partner < n && std::abs(strongest) > 0.9) {
      reason +=
          "; confounded with " + factors[partner].name + " (correlation " + format(strongest) + ")";
    }
    s.reason[worst] = reason;
  }
  return s;
}

}  // namespace waverley::energy::identification
