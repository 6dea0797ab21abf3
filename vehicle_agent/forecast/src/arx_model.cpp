#include "waverley/forecast/arx_model.hpp"

#include "waverley/protocol/invalid.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace waverley::forecast {
namespace {

// The regressors of step t: the inputs at t, t-1, ..., t-lags+1 (clamped at the start), then 1.
void regressors_at(const Sequence& s, Eigen::Index t, int lags, Eigen::VectorXd& phi) {
  const Eigen::Index n = s.inputs.rows();
  for (int l = 0; l < lags; ++l) {
    phi.segment(l * n, n) = s.inputs.col(std::max<Eigen::Index>(t - l, 0));
  }
  phi(lags * n) = 1.0;
}

}  // namespace

bool ArxOptions::IsValid(std::string* error) const {
  if (lags < 1) return invalid(error, "lags must be >= 1");
  if (!(ridge >= 0.0)) return invalid(error, "ridge must be >= 0");
  return true;
}

ArxModel fit_arx(const std::vector<Sequence>& sequences, const ArxOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("arx options: " + error);
  if (sequences.empty()) throw std::invalid_argument("arx: no sequences");
  const Eigen::Index n = sequences.front().inputs.rows();
  const Eigen::Index m = sequences.front().targets.rows();
  const Eigen::Index width = options.lags * n + 1;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(width, width);  // sum phi phi'
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(width, m);     // sum phi y'
  Eigen::VectorXd phi(width);
  Eigen::Index rows = 0;
  for (const Sequence& s : sequences) {
    if (s.inputs.rows() != n || s.targets.rows() != m || s.targets.cols() != s.inputs.cols()) {
      throw std::invalid_argument("arx: every sequence must have the same inputs and outputs");
    }
    // The first lags - 1 steps have no full history: they are not fitted on.
    for (Eigen::Index t = options.lags - 1; t < s.steps(); ++t, ++rows) {
      regressors_at(s, t, options.lags, phi);
      gram.selfadjointView<Eigen::Lower>().rankUpdate(phi);
      cross.noalias() += phi * s.targets.col(t).transpose();
    }
  }
  if (rows < width) {
    throw std::invalid_argument("arx: " + std::to_string(rows) + " usable steps for " +
                                std::to_string(width) + " coefficients per output");
  }
  gram = gram.selfadjointView<Eigen::Lower>();
  const double mean_square = gram.diagonal().mean();
  gram.diagonal().array() += options.ridge * mean_square;
  ArxModel model;
  model.inputs = static_cast<int>(n);
  model.lags = options.lags;
  model.coefficients = gram.ldlt().solve(cross).transpose();
  return model;
}

ArxStepper::ArxStepper(const ArxModel& model)
    : model_(&model),
      regressors_(Eigen::VectorXd::Zero(model.lags * model.inputs + 1)),
      output_(model.outputs()) {
  regressors_(regressors_.size() - 1) = 1.0;
}

void ArxStepper::reset() { started_ = false; }

const Eigen::VectorXd& ArxStepper::step(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index n = model_->inputs;
  if (x.size() != n) throw std::invalid_argument("arx step: wrong input size");
  if (!started_) {
    for (int l = 0; l < model_->lags; ++l) regressors_.segment(l * n, n) = x;
    started_ = true;
  } else {
    // Shift the history back one lag, oldest dropped, then x at lag 0.
    for (int l = model_->lags - 1; l > 0; --l) {
      regressors_.segment(l * n, n) = regressors_.segment((l - 1) * n, n);
    }
    regressors_.head(n) = x;
  }
  output_.noalias() = model_->coefficients * regressors_;
  return output_;
}

}  // namespace waverley::forecast
