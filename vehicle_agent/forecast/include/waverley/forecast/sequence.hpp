// A logged sequence as the predictors learn from it: column t of `inputs` is what step t sees,
// column t of `targets` what it should predict (the next step's values).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace waverley::forecast {

struct Sequence {
  Eigen::MatrixXd inputs;   // features x steps
  Eigen::MatrixXd targets;  // outputs x steps

  Eigen::Index steps() const { return inputs.cols(); }
};

}  // namespace waverley::forecast
