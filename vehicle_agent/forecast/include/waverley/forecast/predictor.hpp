// A one-step predictor as a forecaster uses it: a network or an ARX model, with the scaling of
// its inputs and outputs, stepped in the logs' own units.
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/forecast/arx_model.hpp"
#include "waverley/forecast/feature_scaling.hpp"
#include "waverley/forecast/network.hpp"
#include "waverley/forecast/network_step.hpp"
#include "waverley/forecast/sequence.hpp"

#include <optional>
#include <vector>

namespace waverley::forecast {

enum class PredictorKind { kLstm, kArx };
inline constexpr core::EnumName<PredictorKind> kPredictorKindNames[] = {
    {PredictorKind::kLstm, "lstm"}, {PredictorKind::kArx, "arx"}};
constexpr const auto& enum_names(PredictorKind) { return kPredictorKindNames; }

struct Predictor {
  FeatureScaling input_scaling, output_scaling;
  std::optional<Network> network;  // exactly one of network and arx is set
  std::optional<ArxModel> arx;

  PredictorKind kind() const { return network ? PredictorKind::kLstm : PredictorKind::kArx; }
  int inputs() const { return static_cast<int>(input_scaling.size()); }
  int outputs() const { return static_cast<int>(output_scaling.size()); }
};

// The scaling of the inputs and of the targets over all of `sequences`.
FeatureScaling fit_input_scaling(const std::vector<Sequence>& sequences);
FeatureScaling fit_target_scaling(const std::vector<Sequence>& sequences);
// `sequences` in the units a predictor with these scalings works in.
std::vector<Sequence> normalised(const std::vector<Sequence>& sequences,
                                 const FeatureScaling& inputs, const FeatureScaling& targets);

// The predictor stepped on raw values: inputs normalised, outputs denormalised, no allocation
// after construction. The predictor must outlive the stepper.
class PredictorStepper {
 public:
  explicit PredictorStepper(const Predictor& predictor);

  void reset();
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& x);

 private:
  const Predictor* predictor_;
  std::optional<NetworkStepper> network_;
  std::optional<ArxStepper> arx_;
  Eigen::VectorXd input_, output_;
};

}  // namespace waverley::forecast
