// Training learns a known linear system, better than persistence by far; the ARX baseline
// recovers its coefficients; and the result depends on the seed, not on the threads.
#include "waverley/forecast/training.hpp"
#include "forecast_test_support.hpp"
#include "waverley/forecast/arx_model.hpp"
#include "waverley/forecast/predictor.hpp"

#include <gtest/gtest.h>

namespace waverley::forecast {
namespace {

using test::linear_system;

std::vector<Sequence> sequences(std::uint64_t first_seed, int count, int steps) {
  std::vector<Sequence> out;
  for (int k = 0; k < count; ++k) out.push_back(linear_system(first_seed + k, steps));
  return out;
}

// Mean squared error of predicting y_{t+1} = y_t, in the same normalised units.
double persistence_loss(const std::vector<Sequence>& normalised_sequences, int feed_in) {
  double sum = 0.0, count = 0.0;
  for (const Sequence& s : normalised_sequences) {
    for (Eigen::Index t = feed_in; t < s.steps(); ++t) {
      const double previous = t > 0 ? s.targets(0, t - 1) : s.targets(0, 0);
      sum += (s.targets(0, t) - previous) * (s.targets(0, t) - previous);
      count += 1.0;
    }
  }
  return sum / count;
}

NetworkShape training_shape() { return test::shape_of(2, 8, 8, 8, 1); }

TrainOptions quick_options() {
  TrainOptions o;
  o.epochs = 40;
  o.window_steps = 50;
  o.feed_in_steps = 10;
  o.batch_windows = 8;
  o.dropout = 0.0;
  o.adam.learning_rate = 1e-2;
  o.patience = 0;
  return o;
}

TEST(ForecastTraining, LearnsAKnownLinearSystem) {
  const std::vector<Sequence> raw_training = sequences(100, 8, 300);
  const std::vector<Sequence> raw_validation = sequences(900, 2, 300);
  const FeatureScaling in = fit_input_scaling(raw_training);
  const FeatureScaling out = fit_target_scaling(raw_training);
  const std::vector<Sequence> training = normalised(raw_training, in, out);
  const std::vector<Sequence> validation = normalised(raw_validation, in, out);

  Network network(training_shape());
  network.initialise(1);
  const double before = sequence_loss(network, validation, 10);
  int reported = 0;
  const TrainResult result = train_network(network, training, validation, quick_options(),
                                           [&reported](const EpochRecord& r, int epochs) {
                                             ++reported;
                                             EXPECT_EQ(r.epoch, reported);
                                             EXPECT_EQ(epochs, 40);
                                           });
  EXPECT_EQ(result.status, TrainStatus::kCompleted);
  EXPECT_EQ(reported, 40);
  const double after = sequence_loss(network, validation, 10);
  EXPECT_EQ(after, result.best_validation_loss);  // it kept the best epoch's parameters
  const double persistence = persistence_loss(validation, 10);
  EXPECT_LT(after, 0.01 * before);
  EXPECT_LT(after, 0.1 * persistence) << "persistence " << persistence;
}

TEST(ForecastTraining, DependsOnTheSeedNotOnTheThreads) {
  const std::vector<Sequence> training = sequences(1, 3, 120);
  TrainOptions o = quick_options();
  o.epochs = 3;
  o.dropout = 0.5;
  o.threads = 1;
  Network one(training_shape());
  one.initialise(4);
  Network two = one;
  train_network(one, training, {}, o);
  o.threads = 2;
  train_network(two, training, {}, o);
  EXPECT_EQ(one.parameters(), two.parameters());
  Network other_seed = two;
  other_seed.initialise(4);
  o.seed = 2;
  train_network(other_seed, training, {}, o);
  EXPECT_NE(other_seed.parameters(), two.parameters());
}

TEST(ForecastTraining, StopsEarlyWhenValidationStopsImproving) {
  const std::vector<Sequence> training = sequences(1, 2, 120);
  TrainOptions o = quick_options();
  o.epochs = 200;
  o.patience = 3;
  // Validation data from another system: training on this one cannot keep improving on it.
  std::vector<Sequence> validation = sequences(50, 1, 120);
  validation[0].targets *= -1.0;
  Network network(training_shape());
  network.initialise(2);
  const TrainResult result = train_network(network, training, validation, o);
  EXPECT_EQ(result.status, TrainStatus::kEarlyStopped);
  EXPECT_LT(result.epochs.size(), 200u);
  EXPECT_EQ(sequence_loss(network, validation, o.feed_in_steps), result.best_validation_loss);
}

TEST(ForecastTraining, RejectsSequencesShorterThanAWindow) {
  Network network(training_shape());
  EXPECT_THROW(train_network(network, sequences(1, 2, 20), {}, quick_options()),
               std::invalid_argument);
  TrainOptions bad = quick_options();
  bad.feed_in_steps = bad.window_steps;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("feed_in_steps"), std::string::npos);
}

TEST(ArxModel, RecoversTheSystemsCoefficients) {
  // One lag: [y_t, u_{t+1}] and the constant are the system's regressors exactly. (With more
  // lags they are collinear, y_t being a y_{t-1} + b u_t, and the coefficients not unique.)
  ArxOptions o;
  o.lags = 1;
  const ArxModel model = fit_arx(sequences(7, 3, 200), o);
  ASSERT_EQ(model.coefficients.rows(), 1);
  ASSERT_EQ(model.coefficients.cols(), 3);
  EXPECT_NEAR(model.coefficients(0, 0), test::kA, 1e-6);
  EXPECT_NEAR(model.coefficients(0, 1), test::kB, 1e-6);
  EXPECT_NEAR(model.coefficients(0, 2), 0.0, 1e-6);

  // Stepped, it predicts the held-out sequence.
  const Sequence held_out = linear_system(99, 100);
  ArxStepper stepper(model);
  double worst = 0.0;
  for (Eigen::Index t = 0; t < held_out.steps(); ++t) {
    worst =
        std::max(worst, std::abs(stepper.step(held_out.inputs.col(t))(0) - held_out.targets(0, t)));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(ArxModel, RejectsTooFewSteps) {
  ArxOptions o;
  o.lags = 4;
  EXPECT_THROW(fit_arx(sequences(1, 1, 5), o), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::forecast
