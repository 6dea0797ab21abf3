#include "waverley/forecast/feature_scaling.hpp"

#include <cmath>
#include <stdexcept>

namespace waverley::forecast {

void FeatureScaling::normalise(Eigen::Ref<Eigen::VectorXd> x) const {
  x.array() = (x.array() - mean.array()) / scale.array();
}

void FeatureScaling::denormalise(Eigen::Ref<Eigen::VectorXd> x) const {
  x.array() = x.array() * scale.array() + mean.array();
}

Eigen::MatrixXd FeatureScaling::normalised(const Eigen::MatrixXd& columns) const {
  return ((columns.colwise() - mean).array().colwise() / scale.array()).matrix();
}

ScalingFit::ScalingFit(Eigen::Index features)
    : mean_(Eigen::VectorXd::Zero(features)), m2_(Eigen::VectorXd::Zero(features)) {}

void ScalingFit::add(const Eigen::MatrixXd& columns) {
  if (columns.rows() != mean_.size()) {
    throw std::invalid_argument("scaling fit: every block must have the same features");
  }
  for (Eigen::Index t = 0; t < columns.cols(); ++t) {
    count_ += 1.0;
    const Eigen::VectorXd delta = columns.col(t) - mean_;
    mean_ += delta / count_;
    m2_.array() += delta.array() * (columns.col(t) - mean_).array();
  }
}

FeatureScaling ScalingFit::result() const {
  if (count_ < 1.0) throw std::invalid_argument("scaling fit: no data");
  FeatureScaling s;
  s.mean = mean_;
  s.scale = (m2_ / count_).cwiseSqrt();
  // A constant feature (a thruster never used in the logs) scales by 1, not by 0.
  for (Eigen::Index i = 0; i < s.scale.size(); ++i) {
    if (!(s.scale(i) > 1e-12 * std::max(1.0, std::abs(s.mean(i))))) s.scale(i) = 1.0;
  }
  return s;
}

}  // namespace waverley::forecast
