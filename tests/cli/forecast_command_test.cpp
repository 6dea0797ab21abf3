// The real `waverley forecast train` on logs the real `waverley sim` wrote: a model file that
// reads back with its predictors and provenance, whole logs held out for validation, and bad
// input exiting 2 naming the option.
#include "../support/temp_dir.hpp"
#include "cli_test_support.hpp"
#include "waverley/forecast/model_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;
using waverley::testing::TempDir;

namespace fs = std::filesystem;

// Three simulated runs of the medium example (three seeds, gusty wind), made once.
class ForecastCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    fs::create_directories(dir_->path());
    std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) +
                     "/examples/missions/waverley-medium.geojson");
    nlohmann::json m = nlohmann::json::parse(in);
    m["planner"] = {{"samples", 300}, {"scenarios", 100}};
    std::ofstream(mission()) << m.dump();
    // And one in calm water with the nominal vessel and exact sensors: the planner's physics is
    // then the plant's own.
    nlohmann::json calm = m;
    calm["environment"] = nlohmann::json::object();
    std::ofstream(path("calm.json")) << calm.dump();
    const CommandRun c = run("sim --mission " + path("calm.json") +
                             " --nominal-plant --noiseless --quiet --out " + path("calm"));
    ASSERT_EQ(c.status, 0) << c.err;
    for (int seed = 1; seed <= 3; ++seed) {
      const CommandRun r =
          run("sim --mission " + mission() + " --seed " + std::to_string(seed) +
              " --wind 3,200,0.8 --quiet --out " + logs() + "/run" + std::to_string(seed));
      ASSERT_EQ(r.status, 0) << r.err;
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string mission() { return (dir_->path() / "mission.json").string(); }
  static std::string logs() { return (dir_->path() / "logs").string(); }
  static std::string path(const std::string& name) { return (dir_->path() / name).string(); }

  static TempDir* dir_;
};

TempDir* ForecastCommand::dir_ = nullptr;

TEST_F(ForecastCommand, HelpListsTheOptions) {
  const CommandRun r = run("forecast train --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--logs", "--model", "--out", "--epochs", "--validation-fraction"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << r.out;
  }
}

TEST_F(ForecastCommand, TrainsAHybridAndHoldsOutAWholeLog) {
  const std::string out = path("hybrid.json");
  const CommandRun r = run("forecast train --logs " + logs() + " --model hybrid --out " + out +
                           " --epochs 2 --latent 4 --hidden 6 --dense 4 --window 40 --feed-in 10"
                           " --validation-fraction 0.3");
  ASSERT_EQ(r.status, 0) << r.err;
  const waverley::forecast::ForecastModel model = waverley::forecast::read_forecast_model(out);
  EXPECT_EQ(model.forecaster, "hybrid");
  ASSERT_EQ(model.predictors.size(), 2u);
  const auto& motion = model.predictors.at("motion");
  const auto& power = model.predictors.at("power");
  ASSERT_TRUE(motion.predictor.network.has_value());
  EXPECT_EQ(motion.predictor.network->shape().hidden, 6);
  EXPECT_EQ(motion.outputs, (std::vector<std::string>{"u_next", "v_next", "r_next"}));
  EXPECT_EQ(power.outputs, (std::vector<std::string>{"P_next"}));
  // One of three logs held out, and it is not among those trained on.
  ASSERT_EQ(model.provenance.validation_logs.size(), 1u);
  EXPECT_EQ(model.provenance.logs.size(), 2u);
  for (const std::string& log : model.provenance.logs) {
    EXPECT_NE(log, model.provenance.validation_logs[0]);
  }
  EXPECT_GT(model.provenance.validation_steps, 0);
  EXPECT_EQ(model.provenance.epochs, 4);  // two per predictor
  EXPECT_NE(r.out.find("validation loss"), std::string::npos) << r.out;
}

TEST_F(ForecastCommand, FitsTheArxBaseline) {
  const std::string out = path("arx.json");
  const CommandRun r = run("forecast train --logs " + logs() + "/run1 " + logs() +
                           "/run2 --model arx --lags 3 "
                           "--out " +
                           out);
  ASSERT_EQ(r.status, 0) << r.err;
  const waverley::forecast::ForecastModel model = waverley::forecast::read_forecast_model(out);
  EXPECT_EQ(model.forecaster, "arx");
  ASSERT_TRUE(model.predictors.at("power").predictor.arx.has_value());
  EXPECT_EQ(model.predictors.at("power").predictor.arx->lags, 3);
}

TEST_F(ForecastCommand, BadInputNamesTheOption) {
  const std::string out = path("never.json");
  CommandRun r = run("forecast train --logs " + logs() + " --model lstm --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  r = run("forecast train --logs " + logs() + " --dropout 1.5 --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--dropout"), std::string::npos) << r.err;
  r = run("forecast train --logs " + path("absent") + " --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--logs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

nlohmann::json horizon(const nlohmann::json& forecaster, double seconds) {
  for (const auto& h : forecaster["horizons"]) {
    if (h["horizon_s"] == seconds) return h;
  }
  return nullptr;
}

TEST_F(ForecastCommand, EvaluatesForecastersAgainstWhatTheVehicleDrew) {
  const std::string model = path("eval_arx.json");
  ASSERT_EQ(run("forecast train --logs " + logs() + " --model arx --out " + model).status, 0);
  const std::string out = path("eval");
  const CommandRun r = run("forecast eval --model " + model + " --logs " + logs() + "/run3 --out " +
                           out + " --origin-every 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(std::ifstream(out + "/forecast_eval.json"));
  ASSERT_EQ(report["forecasters"].size(), 3u);
  EXPECT_EQ(report["forecasters"][0]["forecaster"], "persistence");
  EXPECT_EQ(report["forecasters"][1]["forecaster"], "physics");
  EXPECT_EQ(report["forecasters"][2]["forecaster"], "arx");
  const auto& persistence = report["forecasters"][0];
  const auto& physics = report["forecasters"][1];
  for (const auto& f : report["forecasters"]) {
    EXPECT_GT(horizon(f, 10.0)["samples"].get<int>(), 20) << f;
    EXPECT_TRUE(f["reliable_horizon_95"].is_object()) << f;  // the logs carry their plans
    EXPECT_GT(f["cpu_us_per_step"].get<double>(), 0.0);
  }
  // Over a gusty mission the manoeuvre-aware physics beats power held constant, by far.
  EXPECT_LT(horizon(physics, 30.0)["rmse_j"].get<double>(),
            0.5 * horizon(persistence, 30.0)["rmse_j"].get<double>());
  EXPECT_GT(horizon(physics, 30.0)["skill_vs_persistence"].get<double>(), 0.5);
  // And over each task leg as a whole, forecast at its start.
  EXPECT_GT(physics["task_legs"]["legs"].get<int>(), 2) << physics;
  EXPECT_LT(physics["task_legs"]["relative_rmse"].get<double>(),
            persistence["task_legs"]["relative_rmse"].get<double>());
  EXPECT_TRUE(fs::exists(out + "/error_vs_horizon.svg"));
  EXPECT_NE(r.out.find("reliable horizon"), std::string::npos) << r.out;
}

// hybrid-wind's motion LSTM takes the anemometer's wind (the simulated vessel logs it);
// residual's one LSTM learns the physics' power error; eval flies the residual as the physics
// with its correction.
TEST_F(ForecastCommand, TrainsTheWindAndResidualForecasters) {
  const std::string small = " --epochs 1 --latent 4 --hidden 6 --dense 4 --window 40 --feed-in 10";
  const std::string wind = path("wind.json");
  CommandRun r =
      run("forecast train --logs " + logs() + " --model hybrid-wind --out " + wind + small);
  ASSERT_EQ(r.status, 0) << r.err;
  const waverley::forecast::ForecastModel w = waverley::forecast::read_forecast_model(wind);
  EXPECT_EQ(w.forecaster, "hybrid-wind");
  const std::vector<std::string>& inputs = w.predictors.at("motion").inputs;
  ASSERT_EQ(inputs.size(), 10u);
  EXPECT_EQ(inputs[8], "wind_u");

  const std::string residual = path("residual.json");
  r = run("forecast train --logs " + logs() + " --model residual --out " + residual + small);
  ASSERT_EQ(r.status, 0) << r.err;
  const waverley::forecast::ForecastModel m = waverley::forecast::read_forecast_model(residual);
  EXPECT_EQ(m.forecaster, "residual");
  ASSERT_EQ(m.predictors.size(), 1u);
  EXPECT_EQ(m.predictors.at("power_residual").outputs,
            (std::vector<std::string>{"P_residual_next"}));

  const std::string out = path("eval_residual");
  r = run("forecast eval --model " + residual + " " + wind + " --logs " + logs() + "/run3 --out " +
          out + " --origin-every 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(std::ifstream(out + "/forecast_eval.json"));
  ASSERT_EQ(report["forecasters"].size(), 4u);
  EXPECT_EQ(report["forecasters"][2]["forecaster"], "residual");
  EXPECT_EQ(report["forecasters"][3]["forecaster"], "hybrid-wind");
  for (const auto& f : report["forecasters"]) {
    EXPECT_TRUE(horizon(f, 10.0)["rmse_j"].is_number()) << f;
  }
}

TEST_F(ForecastCommand, PhysicsIsExactWhereThePlantIsTheModel) {
  // Calm water, the nominal vessel, exact sensors: what is left is the thrusters' lag and the
  // discretisation, a few per cent.
  const std::string out = path("eval_calm");
  const CommandRun r = run("forecast eval --logs " + path("calm") + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(std::ifstream(out + "/forecast_eval.json"));
  const auto& physics = report["forecasters"][1];
  for (double h : {1.0, 10.0, 30.0}) {
    EXPECT_LT(horizon(physics, h)["relative_rmse"].get<double>(), 0.1) << h;
  }
  EXPECT_FALSE(physics["reliable_horizon_50"]["crossed"].get<bool>()) << physics;
}

TEST_F(ForecastCommand, EvalRefusesAModelOfAnotherVessel) {
  const std::string model = path("eval_otter.json");
  ASSERT_EQ(run("forecast train --logs " + logs() + " --model arx --out " + model).status, 0);
  const CommandRun r = run("forecast eval --model " + model + " --vessel otter --logs " + logs() +
                           " --out " + path("never"));
  EXPECT_EQ(r.status, 2) << r.err;
}

}  // namespace
