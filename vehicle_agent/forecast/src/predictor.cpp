#include "waverley/forecast/predictor.hpp"

#include <stdexcept>

namespace waverley::forecast {
namespace {

template <typename Columns>
FeatureScaling fit_scaling(const std::vector<Sequence>& sequences, Columns columns) {
  if (sequences.empty()) throw std::invalid_argument("scaling: no sequences");
  ScalingFit fit(columns(sequences.front()).rows());
  for (const Sequence& s : sequences) fit.add(columns(s));
  return fit.result();
}

}  // namespace

FeatureScaling fit_input_scaling(const std::vector<Sequence>& sequences) {
  return fit_scaling(sequences,
                     [](const Sequence& s) -> const Eigen::MatrixXd& { return s.inputs; });
}

FeatureScaling fit_target_scaling(const std::vector<Sequence>& sequences) {
  return fit_scaling(sequences,
                     [](const Sequence& s) -> const Eigen::MatrixXd& { return s.targets; });
}

std::vector<Sequence> normalised(const std::vector<Sequence>& sequences,
                                 const FeatureScaling& inputs, const FeatureScaling& targets) {
  std::vector<Sequence> out;
  out.reserve(sequences.size());
  for (const Sequence& s : sequences) {
    out.push_back({inputs.normalised(s.inputs), targets.normalised(s.targets)});
  }
  return out;
}

PredictorStepper::PredictorStepper(const Predictor& predictor)
    : predictor_(&predictor), input_(predictor.inputs()), output_(predictor.outputs()) {
  if (predictor.network.has_value() == predictor.arx.has_value()) {
    throw std::invalid_argument("predictor: exactly one of a network and an ARX model");
  }
  if (predictor.network) network_.emplace(*predictor.network);
  if (predictor.arx) arx_.emplace(*predictor.arx);
}

void PredictorStepper::reset() {
  if (network_) network_->reset();
  if (arx_) arx_->reset();
}

const Eigen::VectorXd& PredictorStepper::step(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != input_.size()) throw std::invalid_argument("predictor step: wrong input size");
  input_ = x;
  predictor_->input_scaling.normalise(input_);
  output_ = network_ ? network_->step(input_) : arx_->step(input_);
  predictor_->output_scaling.denormalise(output_);
  return output_;
}

}  // namespace waverley::forecast
