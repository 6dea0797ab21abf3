#include "waverley/forecast/forecaster_training.hpp"

#include "waverley/core/random.hpp"
#include "waverley/forecast/log_table.hpp"
#include "waverley/forecast/predictor.hpp"
#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <functional>
#include <stdexcept>

namespace waverley::forecast {
namespace {

namespace fs = std::filesystem;
constexpr const char* kLogFile = "timeseries.csv";

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The pairs of one role from each log, concatenated (the names are the same for every log of
// the same vessel; a log of another thruster count is refused).
using PairsOf = std::function<TrainingPairs(const LogTable&)>;

TrainingPairs gather(const std::vector<std::string>& logs, const PairsOf& pairs_of) {
  TrainingPairs all;
  for (const std::string& path : logs) {
    TrainingPairs p = pairs_of(LogTable::read(path));
    if (all.inputs.empty()) {
      all.inputs = p.inputs;
      all.outputs = p.outputs;
    } else if (p.inputs != all.inputs) {
      throw Error(ErrorCode::kInvalidField,
                  "the log \"" + path + "\" has other columns than the first log (another vessel?)",
                  "--logs");
    }
    for (Sequence& s : p.sequences) all.sequences.push_back(std::move(s));
  }
  return all;
}

std::int64_t steps_in(const std::vector<Sequence>& sequences) {
  std::int64_t n = 0;
  for (const Sequence& s : sequences) n += s.steps();
  return n;
}

}  // namespace

bool ForecasterTrainingOptions::IsValid(std::string* error) const {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) return invalid(error, "step_s must be > 0");
  NetworkShape shape;
  shape.latent = latent;
  shape.hidden = hidden;
  shape.dense = dense;
  std::string why;
  if (!shape.IsValid(&why)) return invalid(error, why);
  if (!train.IsValid(&why)) return invalid(error, why);
  if (!arx.IsValid(&why)) return invalid(error, "arx " + why);
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0)) {
    return invalid(error, "validation_fraction must be in [0, 1)");
  }
  return true;
}

std::vector<std::string> find_logs(const std::vector<std::string>& paths) {
  std::vector<std::string> logs;
  for (const std::string& path : paths) {
    const fs::path p(path);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      logs.push_back(p.string());
    } else if (fs::is_regular_file(p / kLogFile, ec)) {
      logs.push_back((p / kLogFile).string());
    } else if (fs::is_directory(p, ec)) {
      const std::size_t before = logs.size();
      for (const auto& entry : fs::recursive_directory_iterator(p, ec)) {
        if (entry.is_regular_file() && entry.path().filename() == kLogFile) {
          logs.push_back(entry.path().string());
        }
      }
      if (logs.size() == before) {
        throw Error(ErrorCode::kNotFound, "no " + std::string(kLogFile) + " under \"" + path + "\"",
                    "--logs");
      }
    } else {
      throw Error(ErrorCode::kNotFound, "\"" + path + "\" does not exist", "--logs");
    }
  }
  std::sort(logs.begin(), logs.end());
  logs.erase(std::unique(logs.begin(), logs.end()), logs.end());
  return logs;
}

ForecasterTraining train_forecaster(const std::vector<std::string>& log_paths, ForecasterKind kind,
                                    const ForecasterTrainingOptions& options,
                                    const ForecasterProgress& progress,
                                    const PhysicsPower* physics) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("forecaster training: " + error);
  if (kind == ForecasterKind::kResidual && physics == nullptr) {
    throw std::invalid_argument("forecaster training: the residual forecaster needs the physics");
  }
  const auto started = std::chrono::steady_clock::now();
  ForecasterTraining out;
  std::vector<std::string> logs = find_logs(log_paths);

  // Split by mission: a seeded shuffle of the logs, the first ones held out.
  core::Rng rng(options.train.seed, 0x5eed);
  for (std::size_t k = logs.size(); k > 1; --k) {
    std::swap(logs[k - 1], logs[rng.below(static_cast<int>(k))]);
  }
  std::size_t held_out = 0;
  if (options.validation_fraction > 0.0 && logs.size() >= 2) {
    held_out = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::lround(options.validation_fraction * logs.size())), 1,
        logs.size() - 1);
  }
  out.validation_logs.assign(logs.begin(), logs.begin() + held_out);
  out.training_logs.assign(logs.begin() + held_out, logs.end());
  std::sort(out.validation_logs.begin(), out.validation_logs.end());
  std::sort(out.training_logs.begin(), out.training_logs.end());

  ForecastModel& model = out.model;
  model.forecaster = std::string(to_string(kind));
  model.step_s = options.step_s;
  double train_loss = 0.0, validation_loss = 0.0;
  int epochs = 0;
  std::int64_t training_steps = 0, validation_steps = 0;
  const double step = options.step_s;
  std::vector<std::pair<const char*, PairsOf>> roles;
  if (kind == ForecasterKind::kResidual) {
    roles.emplace_back("power_residual", [step, physics](const LogTable& log) {
      return power_residual_pairs(log, step, *physics);
    });
  } else {
    const bool wind = kind == ForecasterKind::kHybridWind;
    roles.emplace_back("motion",
                       [step, wind](const LogTable& log) { return motion_pairs(log, step, wind); });
    roles.emplace_back("power", [step](const LogTable& log) { return power_pairs(log, step); });
  }
  for (const auto& [role, pairs_of] : roles) {
    TrainingPairs training = gather(out.training_logs, pairs_of);
    TrainingPairs validation = gather(out.validation_logs, pairs_of);
    if (training.sequences.empty()) {
      throw Error(ErrorCode::kInvalidField,
                  std::string("the training logs have no ") + role + " data", "--logs");
    }
    const bool window_fits =
        kind == ForecasterKind::kArx ||
        std::any_of(training.sequences.begin(), training.sequences.end(),
                    [&](const Sequence& s) { return s.steps() >= options.train.window_steps; });
    if (!window_fits) {
      throw Error(ErrorCode::kInvalidField,
                  std::string("no stretch of ") + role + " data in the training logs is " +
                      std::to_string(options.train.window_steps) + " steps long",
                  "--window");
    }
    training_steps += steps_in(training.sequences);
    validation_steps += steps_in(validation.sequences);
    NamedPredictor& named = model.predictors[role];
    named.inputs = training.inputs;
    named.outputs = training.outputs;
    Predictor& p = named.predictor;
    p.input_scaling = fit_input_scaling(training.sequences);
    p.output_scaling = fit_target_scaling(training.sequences);
    const std::vector<Sequence> train_set =
        normalised(training.sequences, p.input_scaling, p.output_scaling);
    const std::vector<Sequence> validation_set =
        normalised(validation.sequences, p.input_scaling, p.output_scaling);
    if (kind == ForecasterKind::kArx) {
      p.arx = fit_arx(train_set, options.arx);
      continue;
    }
    NetworkShape shape;
    shape.inputs = static_cast<int>(training.inputs.size());
    shape.outputs = static_cast<int>(training.outputs.size());
    shape.latent = options.latent;
    shape.hidden = options.hidden;
    shape.dense = options.dense;
    p.network.emplace(shape);
    p.network->initialise(options.train.seed);
    const TrainResult result =
        train_network(*p.network, train_set, validation_set, options.train,
                      [&progress, role = std::string(role)](const EpochRecord& r, int total) {
                        if (progress) progress(role, r, total);
                      });
    if (result.best_epoch > 0) {
      train_loss += result.epochs[result.best_epoch - 1].train_loss;
      validation_loss += result.best_validation_loss;
    }
    epochs += static_cast<int>(result.epochs.size());
    out.results.emplace(role, result);
  }

  Provenance& prov = model.provenance;
  prov.created_utc = utc_now();
  prov.tool = "waverley forecast train --model " + model.forecaster;
  prov.logs = out.training_logs;
  prov.validation_logs = out.validation_logs;
  prov.training_steps = training_steps;
  prov.validation_steps = validation_steps;
  prov.epochs = epochs;
  prov.seed = options.train.seed;
  // The predictors' mean normalised losses (the ARX models report none).
  const double roles_trained = static_cast<double>(out.results.size());
  prov.train_loss = roles_trained > 0 ? train_loss / roles_trained : std::nan("");
  prov.validation_loss = roles_trained > 0 && !out.validation_logs.empty()
                             ? validation_loss / roles_trained
                             : std::nan("");
  prov.training_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace waverley::forecast
