// Model files round-trip bit for bit, and a malformed one is refused naming its field.
#include "waverley/forecast/model_file.hpp"
#include "../support/temp_dir.hpp"
#include "forecast_test_support.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace waverley::forecast {
namespace {

ForecastModel lstm_model() {
  const std::vector<Sequence> data = {test::linear_system(1, 100)};
  const NetworkShape shape = test::shape_of(2, 3, 4, 3, 1);
  ForecastModel m;
  m.forecaster = "hybrid";
  NamedPredictor& power = m.predictors["power"];
  power.inputs = {"P", "duty_next"};
  power.outputs = {"P_next"};
  power.predictor = {fit_input_scaling(data), fit_target_scaling(data), Network(shape), {}};
  power.predictor.network->initialise(5);
  m.provenance.created_utc = "2026-12-23T12:00:00Z";
  m.provenance.tool = "test";
  m.provenance.logs = {"/logs/a", "/logs/b"};
  m.provenance.training_steps = 1000;
  m.provenance.validation_steps = 100;
  m.provenance.epochs = 12;
  m.provenance.seed = 42;
  m.provenance.train_loss = 0.0123456789;
  m.provenance.validation_loss = std::nan("");
  m.provenance.training_seconds = 1.5;
  return m;
}

ForecastModel arx_model() {
  ForecastModel m = lstm_model();
  m.forecaster = "arx";
  const std::vector<Sequence> data = {test::linear_system(1, 100)};
  ArxOptions o;
  o.lags = 3;
  // Two roles, as a forecaster with a motion and a power predictor has.
  m.predictors["motion"] = m.predictors["power"];
  for (auto& [role, named] : m.predictors) {
    named.predictor.network.reset();
    named.predictor.arx = fit_arx(data, o);
  }
  return m;
}

void expect_same_outputs(const Predictor& a, const Predictor& b) {
  PredictorStepper sa(a), sb(b);
  const Sequence s = test::linear_system(8, 30);
  for (Eigen::Index t = 0; t < s.steps(); ++t) {
    EXPECT_EQ(sa.step(s.inputs.col(t))(0), sb.step(s.inputs.col(t))(0));
  }
}

TEST(ForecastModelFile, RoundTripsAnLstmBitForBit) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path());
  const ForecastModel m = lstm_model();
  const std::string path = (dir.path() / "model.json").string();
  write_forecast_model(path, m);
  const ForecastModel back = read_forecast_model(path);
  EXPECT_EQ(back.forecaster, "hybrid");
  EXPECT_EQ(back.step_s, m.step_s);
  ASSERT_EQ(back.predictors.size(), 1u);
  const NamedPredictor& a = back.predictors.at("power");
  const NamedPredictor& b = m.predictors.at("power");
  EXPECT_EQ(a.inputs, b.inputs);
  EXPECT_EQ(a.outputs, b.outputs);
  ASSERT_TRUE(a.predictor.network.has_value());
  EXPECT_EQ(a.predictor.network->shape(), b.predictor.network->shape());
  EXPECT_EQ(a.predictor.network->parameters(), b.predictor.network->parameters());
  EXPECT_EQ(a.predictor.input_scaling.scale, b.predictor.input_scaling.scale);
  EXPECT_EQ(back.provenance.logs, m.provenance.logs);
  EXPECT_EQ(back.provenance.train_loss, m.provenance.train_loss);
  EXPECT_TRUE(std::isnan(back.provenance.validation_loss));
  EXPECT_EQ(back.provenance.seed, 42u);
  expect_same_outputs(a.predictor, b.predictor);
}

TEST(ForecastModelFile, RoundTripsAnArxModel) {
  const ForecastModel m = arx_model();
  const ForecastModel back = parse_forecast_model(forecast_model_json(m));
  EXPECT_EQ(back.forecaster, "arx");
  ASSERT_EQ(back.predictors.size(), 2u);
  for (const auto& [role, named] : back.predictors) {
    const Predictor& a = named.predictor;
    const Predictor& b = m.predictors.at(role).predictor;
    ASSERT_TRUE(a.arx.has_value()) << role;
    EXPECT_FALSE(a.network.has_value());
    EXPECT_EQ(a.arx->lags, 3);
    EXPECT_EQ(a.arx->coefficients, b.arx->coefficients);
    expect_same_outputs(a, b);
  }
}

std::string error_field(const nlohmann::json& document) {
  try {
    parse_forecast_model(document);
  } catch (const Error& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(ForecastModelFile, NamesTheFieldItRefuses) {
  const nlohmann::json good = forecast_model_json(lstm_model());
  nlohmann::json j = good;
  nlohmann::json& power = j["predictors"]["power"];
  power["network"]["parameters"].erase(0);
  EXPECT_EQ(error_field(j), "/predictors/power/network/parameters");
  j = good;
  j["predictors"]["power"]["scaling"]["input_scale"][1] = 0.0;
  EXPECT_EQ(error_field(j), "/predictors/power/scaling/input_scale/1");
  j = good;
  j["predictors"]["power"]["outputs"].push_back("extra");
  EXPECT_EQ(error_field(j), "/predictors/power/scaling/output_mean");
  j = good;
  j["predictors"]["power"]["kind"] = "gru";
  EXPECT_EQ(error_field(j), "/predictors/power/kind");
  j = good;
  j["predictors"]["power"]["network"]["hiden"] = 4;
  EXPECT_EQ(error_field(j), "/predictors/power/network/hiden");
  j = good;
  j["predictors"] = nlohmann::json::object();
  EXPECT_EQ(error_field(j), "/predictors");
  j = good;
  j["step_s"] = -0.1;
  EXPECT_EQ(error_field(j), "/step_s");
  j = good;
  j["format"] = "something-else";
  EXPECT_EQ(error_field(j), "/format");
  j = good;
  j.erase("provenance");
  EXPECT_EQ(error_field(j), "/provenance");
}

}  // namespace
}  // namespace waverley::forecast
