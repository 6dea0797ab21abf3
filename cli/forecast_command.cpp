// `waverley forecast train` and `waverley forecast eval` (issue 13, part 3): the onboard
// forecaster's predictors trained from agent logs, split into training and validation by
// mission, written as a model file (vehicle_agent/forecast/README.md); and forecasters evaluated
// on held-out logs against what the vehicle then drew, with the paper's reliable horizon.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/agent/forecast_evaluation.hpp"
#include "waverley/agent/forecaster_choice.hpp"
#include "waverley/agent/physics_forecaster.hpp"
#include "waverley/core/svg.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/forecast/forecaster_training.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace waverley::cli {
namespace {

// The --vessel option's vessel; its errors name the option.
protocol::Vessel vessel_option(const std::string& ref) {
  try {
    return load_vessel(ref);
  } catch (const Error& e) {
    throw Error(e.code(), e.message(), "--vessel");
  }
}

struct ForecastTrainArguments {
  std::vector<std::string> logs;
  std::string model = "hybrid";
  std::string vessel = "waverley-asv";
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
    throw Error(ErrorCode::kInvalidField,
                "\"" + a.model + "\" is not a forecaster (" +
                    core::quoted_names<forecast::ForecasterKind>() + ")",
                "--model");
  }
  std::string why;
  if (!a.options.IsValid(&why)) throw Error(ErrorCode::kInvalidField, why, option_of(why));
  // The residual learns the error of the physics' power: the vessel's curves and hotel load.
  std::optional<forecast::PhysicsPower> physics;
  if (*kind == forecast::ForecasterKind::kResidual) {
    const protocol::Vessel vessel = vessel_option(a.vessel);
    physics = forecast::PhysicsPower{vessel.hotel.mean_w,
                                     [thrusters = vessel.thrusters](const Eigen::VectorXd& duty) {
                                       return energy::curve_power_at_duties(thrusters, duty);
                                     }};
  }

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
      },
      physics ? &*physics : nullptr);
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
      "Train the forecaster's predictors (motion and power, or the physics' power residual) from "
      "agent logs (timeseries.csv), holding whole logs out for validation, and write the model "
      "file (--out)",
      run_forecast_train);
  forecast::ForecasterTrainingOptions& o = args->options;
  c->add_option("--logs", args->logs,
                "Log directories (each with timeseries.csv, or searched for them) or CSV files")
      ->required();
  c->add_option("--model", args->model,
                "hybrid (the paper's two LSTMs around the control copies), hybrid-wind (its "
                "motion LSTM also sees the anemometer's wind; logs need wind_x, wind_y), residual "
                "(the physics forecaster with an LSTM of its power's error) or arx (the hybrid's "
                "two predictors as linear ARX models)")
      ->capture_default_str();
  c->add_option("--vessel", args->vessel,
                "The vessel that flew the logs (preset or file): its curves are the residual's "
                "physics")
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

struct ForecastEvalArguments {
  std::vector<std::string> models;
  std::vector<std::string> logs;
  std::string vessel = "waverley-asv";
  std::string out;
  agent::ForecastEvaluationOptions options;
};

nlohmann::ordered_json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json reliable_json(const std::optional<forecast::ReliableHorizon>& r) {
  if (!r) return nullptr;
  return {{"crossed", r->crossed}, {"horizon_s", r->horizon_s}};
}

nlohmann::ordered_json figures_json(const agent::ForecasterFigures& f) {
  nlohmann::ordered_json horizons = nlohmann::ordered_json::array();
  for (const agent::HorizonFigures& h : f.horizons) {
    horizons.push_back({{"horizon_s", h.horizon_s},
                        {"samples", h.samples},
                        {"bias_j", number_or_null(h.bias_j)},
                        {"rmse_j", number_or_null(h.rmse_j)},
                        {"band95_j", {number_or_null(h.band_low_j), number_or_null(h.band_high_j)}},
                        {"relative_rmse", number_or_null(h.relative_rmse)},
                        {"skill_vs_persistence", number_or_null(h.skill_vs_persistence)},
                        {"skill_vs_physics", number_or_null(h.skill_vs_physics)},
                        {"sigma_band_95", number_or_null(h.sigma_band_95)},
                        {"sigma_band_50", number_or_null(h.sigma_band_50)}});
  }
  return {{"forecaster", f.forecaster},
          {"reliable_horizon_95", reliable_json(f.reliable_95)},
          {"reliable_horizon_50", reliable_json(f.reliable_50)},
          {"cpu_us_per_step", f.cpu_us_per_step},
          {"task_legs",
           {{"legs", f.legs},
            {"bias_j", number_or_null(f.leg_bias_j)},
            {"rmse_j", number_or_null(f.leg_rmse_j)},
            {"relative_rmse", number_or_null(f.leg_relative_rmse)}}},
          {"horizons", horizons}};
}

// RMSE of the energy forecast against the horizon, one line per forecaster.
std::string error_vs_horizon_svg(const std::vector<agent::ForecasterFigures>& figures) {
  static const char* colours[] = {"#999999", "#0072B2", "#009E73", "#D55E00", "#CC79A7", "#E69F00"};
  constexpr int kWidth = 640, kHeight = 400, kLeft = 70, kRight = 150, kTop = 40, kBottom = 50;
  double top = 1.0, last = 1.0;
  for (const agent::ForecasterFigures& f : figures) {
    for (const agent::HorizonFigures& h : f.horizons) {
      if (std::isfinite(h.rmse_j)) top = std::max(top, h.rmse_j * 1.1);
      last = std::max(last, h.horizon_s);
    }
  }
  const double w = kWidth - kLeft - kRight, height = kHeight - kTop - kBottom;
  const auto x_of = [&](double t) { return kLeft + w * t / last; };
  const auto y_of = [&](double e) { return kTop + height * (1.0 - e / top); };
  core::Svg svg(kWidth, kHeight);
  svg.text(kLeft + w / 2.0, 20, "energy forecast error (RMSE) against horizon", "middle", 13);
  svg.line(kLeft, kTop + height, kLeft + w, kTop + height, "#333333");
  svg.line(kLeft, kTop, kLeft, kTop + height, "#333333");
  for (int k = 0; k <= 4; ++k) {
    svg.text(x_of(last * k / 4.0), kTop + height + 14, core::fixed(last * k / 4.0, 0), "middle");
    svg.text(kLeft - 6, y_of(top * k / 4.0) + 4, core::fixed(top * k / 4.0, 0), "end");
  }
  svg.text(kLeft + w / 2.0, kHeight - 12, "horizon (s)", "middle");
  svg.text(14, kTop - 10, "RMSE (J)");
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const char* colour = colours[i % std::size(colours)];
    std::vector<std::pair<double, double>> points;
    for (const agent::HorizonFigures& h : figures[i].horizons) {
      if (h.samples > 0) points.emplace_back(x_of(h.horizon_s), y_of(h.rmse_j));
    }
    svg.polyline(points, colour);
    svg.line(kLeft + w + 12, kTop + 16.0 * i, kLeft + w + 32, kTop + 16.0 * i, colour, 2.0);
    svg.text(kLeft + w + 36, kTop + 16.0 * i + 4, figures[i].forecaster);
  }
  return svg.finish();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!(out << text)) {
    throw Error(ErrorCode::kInvalidField, "cannot write \"" + path.string() + "\"", "--out");
  }
}

void run_forecast_eval(const ForecastEvalArguments& a) {
  std::string why;
  if (!a.options.IsValid(&why)) throw Error(ErrorCode::kInvalidField, why, "--origin-every");
  const protocol::Vessel vessel = vessel_option(a.vessel);
  const std::vector<std::string> logs = forecast::find_logs(a.logs);
  std::vector<std::shared_ptr<const forecast::ForecastModel>> models;
  for (const std::string& path : a.models) {
    try {
      models.push_back(
          std::make_shared<const forecast::ForecastModel>(forecast::read_forecast_model(path)));
    } catch (const Error& e) {
      throw Error(e.code(), path + ": " + e.what(), "--model");
    }
  }
  const double step = models.empty() ? 0.1 : models.front()->step_s;
  agent::PersistenceForecaster persistence(step);
  agent::PhysicsForecasterOptions physics_options;
  physics_options.step_s = step;
  agent::PhysicsForecaster physics(vessel, physics_options);
  std::vector<std::unique_ptr<agent::EnergyForecaster>> learned;
  std::vector<agent::EnergyForecaster*> forecasters = {&persistence, &physics};
  for (std::size_t k = 0; k < models.size(); ++k) {
    try {
      learned.push_back(agent::forecaster_for(models[k], vessel));
    } catch (const Error& e) {
      throw Error(e.code(), a.models[k] + ": " + e.what() + " (vessel " + vessel.name + ")",
                  "--model");
    }
    forecasters.push_back(learned.back().get());
  }
  std::filesystem::create_directories(a.out);

  ProgressBar bar("evaluating");
  const std::vector<agent::ForecasterEvaluation> evaluations = agent::evaluate_forecasters(
      logs, vessel, forecasters, a.options,
      [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  const std::vector<agent::ForecasterFigures> figures = agent::summarise(evaluations);

  nlohmann::ordered_json doc;
  doc["logs"] = logs;
  doc["models"] = a.models;
  doc["vessel"] = vessel.name;
  doc["step_s"] = step;
  doc["origin_every_s"] = a.options.origin_every_s;
  doc["feed_in_s"] = a.options.feed_in_s;
  doc["forecasters"] = nlohmann::ordered_json::array();
  for (const agent::ForecasterFigures& f : figures) doc["forecasters"].push_back(figures_json(f));
  const std::filesystem::path out(a.out);
  write_text(out / "forecast_eval.json", protocol::json_text(doc, 2) + "\n");
  write_text(out / "error_vs_horizon.svg", error_vs_horizon_svg(figures));

  std::cout << "forecast evaluation on " << logs.size() << " logs ("
            << evaluations.front().forecasts << " origins)\n";
  for (const agent::ForecasterFigures& f : figures) {
    std::cout << "  " << f.forecaster << ":";
    for (const agent::HorizonFigures& h : f.horizons) {
      if (h.horizon_s == 10.0 || h.horizon_s == 30.0 || h.horizon_s == 60.0) {
        std::cout << " RMSE@" << h.horizon_s << "s " << core::fixed(h.rmse_j, 1) << " J";
      }
    }
    const auto horizon = [](const std::optional<forecast::ReliableHorizon>& r) {
      if (!r) return std::string("n/a");
      return (r->crossed ? "" : ">= ") + core::fixed(r->horizon_s, 1) + " s";
    };
    std::cout << "; per task leg RMSE " << core::fixed(f.leg_rmse_j, 1) << " J ("
              << core::fixed(100.0 * f.leg_relative_rmse, 1) << " %, " << f.legs << " legs)";
    std::cout << "; reliable horizon 95 % " << horizon(f.reliable_95) << ", 50 % "
              << horizon(f.reliable_50) << "; " << core::fixed(f.cpu_us_per_step, 2)
              << " us/step\n";
  }
  std::cout << "report in " << (out / "forecast_eval.json").string() << "\n";
}

void add_eval(CLI::App& forecast_app) {
  const auto [c, args] = add_command<ForecastEvalArguments>(
      forecast_app, "eval",
      "Evaluate forecasters on agent logs: persistence, the planner's physics and each --model, "
      "against the energy the vehicle then drew (error against horizon, skill, the paper's "
      "reliable horizon); writes forecast_eval.json and error_vs_horizon.svg into --out",
      run_forecast_eval);
  c->add_option("--model", args->models, "Model files (waverley forecast train) to evaluate");
  c->add_option("--logs", args->logs,
                "Log directories (each with timeseries.csv, or searched for them) or CSV files")
      ->required();
  c->add_option("--vessel", args->vessel, "The vessel that flew the logs (preset or file)")
      ->capture_default_str();
  c->add_option("--out", args->out, "Directory for the report")->required();
  c->add_option("--origin-every", args->options.origin_every_s, "Seconds between forecast origins")
      ->capture_default_str();
  c->add_option("--feed-in", args->options.feed_in_s,
                "Seconds of each log observed before its first origin")
      ->capture_default_str();
}

void add_forecast_command(CLI::App& app) {
  CLI::App* forecast_app = app.add_subcommand(
      "forecast",
      "The onboard energy forecaster: train its predictors from agent logs, evaluate forecasters");
  forecast_app->require_subcommand(1);
  add_train(*forecast_app);
  add_eval(*forecast_app);
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("forecast", add_forecast_command);

}  // namespace waverley::cli
