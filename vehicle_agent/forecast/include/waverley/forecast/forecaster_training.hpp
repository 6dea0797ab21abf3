// Training a forecaster's predictors from agent logs (issue 13, part 3): the logs found under
// the given paths, split into training and validation by mission (whole logs, never samples),
// the motion and power pairs cut at the model's step, scalings fitted on the training logs, each
// predictor trained, and the model file's provenance filled in.
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/forecast/arx_model.hpp"
#include "waverley/forecast/model_file.hpp"
#include "waverley/forecast/training.hpp"
#include "waverley/forecast/training_data.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace waverley::forecast {

// The forecasters this build trains:
//  - hybrid: the paper's two LSTMs (motion, power) around the control copies;
//  - hybrid-wind: the same, the motion LSTM also seeing the anemometer's wind;
//  - residual: the physics forecaster with an LSTM of its power's error (role "power_residual");
//  - arx: the hybrid's two predictors as ARX models (the linear baseline).
enum class ForecasterKind { kHybrid, kHybridWind, kResidual, kArx };
inline constexpr core::EnumName<ForecasterKind> kForecasterKindNames[] = {
    {ForecasterKind::kHybrid, "hybrid"},
    {ForecasterKind::kHybridWind, "hybrid-wind"},
    {ForecasterKind::kResidual, "residual"},
    {ForecasterKind::kArx, "arx"}};
constexpr const auto& enum_names(ForecasterKind) { return kForecasterKindNames; }
inline std::string_view to_string(ForecasterKind k) { return core::name_of(k); }

struct ForecasterTrainingOptions {
  double step_s = 0.1;  // the predictors' step (the paper's 10 Hz), > 0
  // The LSTMs' widths (inputs and outputs come from the data): the paper's pattern, sized so
  // that a 15 s forecast at 10 Hz costs well under a millisecond.
  int latent = 16, hidden = 32, dense = 16;
  TrainOptions train;
  ArxOptions arx;
  // Of the logs, held out for validation (early stopping and the reported loss), in [0, 1). At
  // least one log is held out when this is > 0 and there are two or more.
  double validation_fraction = 0.1;

  bool IsValid(std::string* error) const;
};

// Every timeseries.csv under `paths`: a file is taken as it is, a directory holding
// timeseries.csv is one log, any other directory is searched recursively. Sorted; throws
// waverley::Error naming the path when a path does not exist or holds no log.
std::vector<std::string> find_logs(const std::vector<std::string>& paths);

struct ForecasterTraining {
  ForecastModel model;
  std::vector<std::string> training_logs, validation_logs;
  std::map<std::string, TrainResult> results;  // by role (LSTM predictors only)
};

// (role, epoch record, epochs) after each epoch of each LSTM predictor.
using ForecasterProgress = std::function<void(const std::string&, const EpochRecord&, int)>;

// `physics`: the physics forecaster's power, which the residual forecaster learns the error of
// (required for it, unused by the others; throws std::invalid_argument without it).
ForecasterTraining train_forecaster(const std::vector<std::string>& log_paths, ForecasterKind kind,
                                    const ForecasterTrainingOptions& options,
                                    const ForecasterProgress& progress = {},
                                    const PhysicsPower* physics = nullptr);

}  // namespace waverley::forecast
