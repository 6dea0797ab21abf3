// Inference is the training code run one step at a time, and allocates nothing per step.
#include "allocation_counter.hpp"
#include "forecast_test_support.hpp"
#include "waverley/forecast/network_step.hpp"
#include "waverley/forecast/predictor.hpp"
#include "waverley/forecast/window_gradient.hpp"

#include <gtest/gtest.h>

namespace waverley::forecast {
namespace {

NetworkShape stepper_shape() { return test::shape_of(2, 16, 32, 16, 1); }

TEST(NetworkStepper, GivesTheOutputsTrainingComputes) {
  Network network(stepper_shape());
  network.initialise(9);
  const Sequence s = test::linear_system(3, 60);
  // The stepper's outputs as targets: training's forward pass over the same inputs must then
  // have no error at all.
  NetworkStepper stepper(network);
  Window w{s.inputs, Eigen::MatrixXd(1, s.steps()), Eigen::VectorXd::Ones(s.steps())};
  for (Eigen::Index t = 0; t < s.steps(); ++t) w.targets.col(t) = stepper.step(s.inputs.col(t));
  EXPECT_EQ(window_loss(network, w), 0.0);
  // And they are not trivially so: other targets have a loss.
  w.targets.array() += 0.1;
  EXPECT_GT(window_loss(network, w), 0.0);
}

TEST(NetworkStepper, BranchesOffAndRestoresItsState) {
  Network network(stepper_shape());
  network.initialise(2);
  const Sequence s = test::linear_system(4, 40);
  NetworkStepper stepper(network);
  for (Eigen::Index t = 0; t < 20; ++t) stepper.step(s.inputs.col(t));
  const Eigen::VectorXd hidden = stepper.hidden(), cell = stepper.cell();
  const double next = stepper.step(s.inputs.col(20))(0);
  for (Eigen::Index t = 21; t < 40; ++t) stepper.step(s.inputs.col(t));  // a forecast's branch
  stepper.set_state(hidden, cell);
  EXPECT_EQ(stepper.step(s.inputs.col(20))(0), next);
  stepper.reset();
  EXPECT_EQ(stepper.hidden().norm(), 0.0);
}

TEST(PredictorStepper, AllocatesNothingPerStep) {
  if (!test::counting_allocations()) GTEST_SKIP() << "AddressSanitizer owns malloc here";
  // The counter counts: a vector's buffer is one allocation.
  const long probe = test::allocation_count();
  { const std::vector<double> buffer(100, 1.0); }
  ASSERT_EQ(test::allocation_count() - probe, 1);
  const std::vector<Sequence> data = {test::linear_system(1, 200)};
  Predictor lstm{fit_input_scaling(data), fit_target_scaling(data), Network(stepper_shape()), {}};
  lstm.network->initialise(1);
  Predictor arx{fit_input_scaling(data),
                fit_target_scaling(data),
                {},
                fit_arx(normalised(data, fit_input_scaling(data), fit_target_scaling(data)))};
  for (const Predictor* p : {&lstm, &arx}) {
    PredictorStepper stepper(*p);
    Eigen::VectorXd x(2);
    double sum = 0.0;
    const long before = test::allocation_count();
    for (Eigen::Index t = 0; t < 150; ++t) {  // a 15 s forecast at 10 Hz
      x = data[0].inputs.col(t);
      sum += stepper.step(x)(0);
    }
    EXPECT_EQ(test::allocation_count() - before, 0);
    EXPECT_TRUE(std::isfinite(sum));
  }
}

TEST(PredictorStepper, WorksInTheLogsUnits) {
  // A predictor fitted on normalised data gives raw predictions: the ARX model of the linear
  // system, stepped on raw inputs, predicts the raw next value.
  const std::vector<Sequence> data = {test::linear_system(1, 200), test::linear_system(2, 200)};
  const FeatureScaling in = fit_input_scaling(data);
  const FeatureScaling out = fit_target_scaling(data);
  EXPECT_GT((in.scale.array() - 1.0).abs().maxCoeff(), 0.05);  // the scaling is not identity
  ArxOptions one_lag;  // the system's own regressors (training_test.cpp)
  one_lag.lags = 1;
  Predictor arx{in, out, {}, fit_arx(normalised(data, in, out), one_lag)};
  PredictorStepper stepper(arx);
  const Sequence held_out = test::linear_system(77, 50);
  for (Eigen::Index t = 0; t < held_out.steps(); ++t) {
    EXPECT_NEAR(stepper.step(held_out.inputs.col(t))(0), held_out.targets(0, t), 1e-6);
  }
  EXPECT_THROW(stepper.step(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::forecast
