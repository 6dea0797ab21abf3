// The linear baseline: an ARX model, each output a linear function of the last `lags` input
// columns and a constant, fitted by ridge-regularised least squares. With the previous values
// among the inputs (P_k beside d_{k+1}, as the power model's inputs are) it is the classic
// autoregressive model with exogenous inputs; a forecaster must beat it to earn its place.
#pragma once

#include "waverley/forecast/sequence.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace waverley::forecast {

struct ArxOptions {
  int lags = 2;         // input columns each prediction uses (t, t-1, ...), >= 1
  double ridge = 1e-8;  // relative to the regressors' mean square, >= 0

  bool IsValid(std::string* error) const;
};

struct ArxModel {
  int inputs = 0;
  int lags = 1;
  // outputs x (lags * inputs + 1): the block for lag l (0: step t) at columns l * inputs, the
  // constant last.
  Eigen::MatrixXd coefficients;

  int outputs() const { return static_cast<int>(coefficients.rows()); }
};

// Throws std::invalid_argument on invalid options, sequences of mixed widths, or fewer
// usable steps than coefficients per output.
ArxModel fit_arx(const std::vector<Sequence>& sequences, const ArxOptions& options = {});

// The model run step by step; before `lags` steps have been seen, the missing lags repeat the
// first input. No allocation after construction.
class ArxStepper {
 public:
  explicit ArxStepper(const ArxModel& model);

  void reset();
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& x);

 private:
  const ArxModel* model_;
  Eigen::VectorXd regressors_;  // [x_t, x_{t-1}, ..., 1]
  Eigen::VectorXd output_;
  bool started_ = false;
};

}  // namespace waverley::forecast
