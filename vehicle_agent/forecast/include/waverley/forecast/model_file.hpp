// The forecaster's model file: its one-step predictors (a network's weights or an ARX model's
// coefficients), each with the scaling of its inputs and outputs and the log columns they are,
// and how it was trained, as JSON:
//   {"format": "waverley-forecast-model", "version": 1, "forecaster": "hybrid" | ...,
//    "step_s": 0.1,
//    "predictors": {"<role>": {"kind": "lstm" | "arx",
//                              "inputs": [names], "outputs": [names],
//                              "scaling": {"input_mean": [...], "input_scale": [...],
//                                          "output_mean": [...], "output_scale": [...]},
//                              "network": {"latent": L, "hidden": H, "dense": D,
//                                          "parameters": [...]}          (lstm)
//                              "arx": {"lags": K, "coefficients": [[...] per output]}}},  (arx)
//    "provenance": {...}}
// The roles are the forecaster's: the paper's hybrid has "motion" (nu_{k+1}) and "power"
// (P_{k+1}). Numbers are written in shortest round-trip form, so a model read back is
// bit-identical.
#pragma once

#include "waverley/forecast/predictor.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace waverley::forecast {

// How a model came to be, so that a model on a vehicle can be traced to its data.
struct Provenance {
  std::string created_utc;                   // ISO 8601
  std::string tool;                          // e.g. "waverley forecast train"
  std::vector<std::string> logs;             // the logs trained on
  std::vector<std::string> validation_logs;  // and those held out (whole missions)
  std::int64_t training_steps = 0;
  std::int64_t validation_steps = 0;
  int epochs = 0;
  std::uint64_t seed = 0;
  double train_loss = 0.0;       // normalised MSE at the kept epoch
  double validation_loss = 0.0;  // likewise, on the held-out missions
  double training_seconds = 0.0;
};

// One predictor and the log columns it reads and predicts.
struct NamedPredictor {
  std::vector<std::string> inputs;   // the predictor's input features, by name
  std::vector<std::string> outputs;  // and its outputs
  Predictor predictor;
};

struct ForecastModel {
  std::string forecaster;  // which forecaster the predictors serve, e.g. "hybrid"
  double step_s = 0.1;     // the predictors' time step (the paper's 10 Hz), > 0
  std::map<std::string, NamedPredictor> predictors;  // by role, at least one
  Provenance provenance;
};

// The predictor of `role`, checked to take `inputs` and give `outputs` (the features its
// forecaster feeds it). Throws waverley::Error naming the predictor when the model lacks the role
// or its features are others (another vessel's thrusters, another model's roles).
const Predictor& predictor_of(const ForecastModel& model, const std::string& role,
                              const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs);

nlohmann::ordered_json forecast_model_json(const ForecastModel& model);
// Throws waverley::Error naming the field (a JSON pointer) on anything malformed or
// inconsistent (a parameter count that does not match the shape, names that do not match the
// scaling, an unknown key).
ForecastModel parse_forecast_model(const nlohmann::json& document);

void write_forecast_model(const std::string& path, const ForecastModel& model);
ForecastModel read_forecast_model(const std::string& path);

}  // namespace waverley::forecast
