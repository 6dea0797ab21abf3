// Which log factors the data identify: from the Fisher information of one group of factors
// (residuals already weighted to unit variance, the nuisance parameters eliminated, the
// residuals' autocorrelation divided out), a factor is identified when the data give it a sigma
// at most `ratio` times its prior sigma. Factors with no information at all are "not excited";
// the others are dropped one at a time, weakest first (dropping one sharpens those confounded
// with it), so that what remains is a set the data pin down together. Private to the
// identification target.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace waverley::energy::identification {

struct FactorScreen {
  std::vector<bool> identified;     // per factor of the group
  std::vector<double> sigma;        // the data's sigma (log space); infinite when not excited
  std::vector<std::string> reason;  // why not, for the factors not identified
};

struct FactorInfo {
  std::string name;
  double prior_sigma = 0.0;  // log space
  std::string excited_by;    // the motion that excites it, for the reason ("surge speed")
  bool candidate = true;     // false: already excluded (its reason is kept)
  std::string excluded_reason;
};

FactorScreen screen_factors(const Eigen::MatrixXd& information,
                            const std::vector<FactorInfo>& factors, double ratio);

// The inverse of a symmetric positive semi-definite matrix restricted to `keep` (others 0).
Eigen::MatrixXd restricted_inverse(const Eigen::MatrixXd& information,
                                   const std::vector<bool>& keep);

}  // namespace waverley::energy::identification
