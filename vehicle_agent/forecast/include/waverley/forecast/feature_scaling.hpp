// Per-feature standardisation, (x - mean) / scale, fitted on the training data and stored with
// the model, so that the vehicle feeds the network what it was trained on.
#pragma once

#include <Eigen/Core>

namespace waverley::forecast {

struct FeatureScaling {
  Eigen::VectorXd mean;
  Eigen::VectorXd scale;  // the standard deviation; 1 for a feature that never varied

  Eigen::Index size() const { return mean.size(); }
  // In place, no allocation.
  void normalise(Eigen::Ref<Eigen::VectorXd> x) const;
  void denormalise(Eigen::Ref<Eigen::VectorXd> x) const;
  // Every column of `columns` (features x steps) normalised.
  Eigen::MatrixXd normalised(const Eigen::MatrixXd& columns) const;
};

// Accumulates the mean and variance of columns from many blocks (Welford's update per column).
class ScalingFit {
 public:
  explicit ScalingFit(Eigen::Index features);
  void add(const Eigen::MatrixXd& columns);  // features x steps
  // Throws std::invalid_argument when nothing was added.
  FeatureScaling result() const;

 private:
  Eigen::VectorXd mean_, m2_;
  double count_ = 0.0;
};

}  // namespace waverley::forecast
