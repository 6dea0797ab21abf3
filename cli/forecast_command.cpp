// `waverley forecast train`: the onboard forecaster's predictors trained from agent logs (issue
// 13, part 3), split into training and validation by mission, written as a model file
// (vehicle_agent/forecast/README.md).
#include "commands.hpp"
#include "progress.hpp"
#include "waverley/forecast/forecaster_training.hpp"
#include "waverley/protocol/error.hpp"

#include <cmath>
#include <iostream>
#include <memory>

namespace waverley::cli {
namespace {

struct ForecastTrainArguments {
  std::vector<std::string> logs;
  std::string model = "hybrid";
  std::string out;
  forecast::ForecasterTrainingOptions options;
};

// The option each field of ForecasterTrainingOptions (and its TrainOptions) is set by, for the
// error that names it.
std::string option_of(const std::string& why) {
  static const std::pair<const char*, const char*> names[] = {
      {"step_s", "--step"},           {"latent", "--latent"},
      {"hidden", "--hidden"},         {"dense", "--dense"},
      {"epochs", "--epochs"},         {"window_steps", "--window"},
      {"feed_in_steps", "--feed-in"}, {"batch_windows", "--batch"},
      {"dropout", "--dropout"},       {"adam: learning_rate", "--learning-rate"},
      {"patience", "--patience"},     {"threads", "--threads"},
      {"arx lags", "--lags"},         {"validation_fraction", "--validation-fraction"}};
  for (const auto& [field, option] : names) {
    if (why.rfind(field, 0) == 0) return option;
  }
  return {};
}

void run_forecast_train(const ForecastTrainArguments& a) {
  const auto kind = core::parse<forecast::ForecasterKind>(a.model);
  if (!kind) {
    throw Error(ErrorCode::kUnsupported,
                "\"" + a.model +
                    "\": this build trains hybrid and arx (hybrid-wind and residual are not built "
                    "yet)",
                "--model");
  }
  std::string why;
  if (!a.options.IsValid(&why)) throw Error(ErrorCode::kInvalidField, why, option_of(why));

  std::unique_ptr<ProgressBar> bar;
  std::string bar_role;
  const forecast::ForecasterTraining trained = forecast::train_forecaster(
      a.logs, *kind, a.options,
      [&](const std::string& role, const forecast::EpochRecord& r, int epochs) {
        if (role != bar_role) {
          bar = std::make_unique<ProgressBar>("training " + role);
          bar_role = role;
        }
        bar->update(static_cast<std::size_t>(r.epoch), static_cast<std::size_t>(epochs));
      });
  bar.reset();
  forecast::write_forecast_model(a.out, trained.model);

  std::cout << "forecaster " << a.model << ": " << trained.training_logs.size()
            << " training logs, " << trained.validation_logs.size() << " held out ("
            << trained.model.provenance.training_steps << " and "
            << trained.model.provenance.validation_steps << " steps)\n";
  for (const auto& [role, result] : trained.results) {
    std::cout << "  " << role << ": " << to_string(result.status) << " after "
              << result.epochs.size() << " epochs, best epoch " << result.best_epoch;
    if (std::isfinite(result.best_validation_loss)) {
      std::cout << ", validation loss " << result.best_validation_loss;
    }
    std::cout << "\n";
  }
  std::cout << "trained in " << trained.model.provenance.training_seconds << " s; model in "
            << a.out << "\n";
}

void add_train(CLI::App& forecast_app) {
  const auto [c, args] = add_command<ForecastTrainArguments>(
      forecast_app, "train",
      "Train the forecaster's motion and power predictors from agent logs (timeseries.csv), "
      "holding whole logs out for validation, and write the model file (--out)",
      run_forecast_train);
  forecast::ForecasterTrainingOptions& o = args->options;
  c->add_option("--logs", args->logs,
                "Log directories (each with timeseries.csv, or searched for them) or CSV files")
      ->required();
  c->add_option("--model", args->model,
                "hybrid (the paper's two LSTMs around the control copies) or arx (the same two "
                "predictors as linear ARX models)")
      ->capture_default_str();
  c->add_option("--out", args->out, "The model file to write (JSON)")->required();
  c->add_option("--step", o.step_s, "The predictors' time step, s (logs are thinned to it)")
      ->capture_default_str();
  c->add_option("--latent", o.latent, "Latent layer width")->capture_default_str();
  c->add_option("--hidden", o.hidden, "LSTM state size")->capture_default_str();
  c->add_option("--dense", o.dense, "Dense layer width")->capture_default_str();
  c->add_option("--epochs", o.train.epochs, "Passes over the training windows")
      ->capture_default_str();
  c->add_option("--window", o.train.window_steps, "Steps back-propagated through per window")
      ->capture_default_str();
  c->add_option("--feed-in", o.train.feed_in_steps,
                "Steps at each window's start that only bring the state up")
      ->capture_default_str();
  c->add_option("--batch", o.train.batch_windows, "Windows per Adam step")->capture_default_str();
  c->add_option("--dropout", o.train.dropout, "Dropout of the dense layer while training")
      ->capture_default_str();
  c->add_option("--learning-rate", o.train.adam.learning_rate, "Adam's step size")
      ->capture_default_str();
  c->add_option("--patience", o.train.patience,
                "Epochs without a lower validation loss before stopping (0: never)")
      ->capture_default_str();
  c->add_option("--lags", o.arx.lags, "ARX: input columns each prediction uses")
      ->capture_default_str();
  c->add_option("--validation-fraction", o.validation_fraction,
                "Fraction of the logs held out for validation (whole missions)")
      ->capture_default_str();
  c->add_option("--seed", o.train.seed, "Seed of the split, initial weights, order and dropout")
      ->capture_default_str();
  c->add_option("--threads", o.train.threads, "Worker threads (0: all cores)")
      ->capture_default_str();
}

void add_forecast_command(CLI::App& app) {
  CLI::App* forecast_app = app.add_subcommand(
      "forecast", "The onboard energy forecaster: train its predictors from agent logs");
  forecast_app->require_subcommand(1);
  add_train(*forecast_app);
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("forecast", add_forecast_command);

}  // namespace waverley::cli
