// The back-propagated gradient against central finite differences, parameter by parameter.
#include "forecast_test_support.hpp"
#include "waverley/core/random.hpp"
#include "waverley/forecast/network.hpp"
#include "waverley/forecast/window_gradient.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::forecast {
namespace {

Window random_window(const NetworkShape& s, int steps, core::Rng& rng) {
  Window w{Eigen::MatrixXd(s.inputs, steps), Eigen::MatrixXd(s.outputs, steps),
           Eigen::VectorXd::Ones(steps)};
  for (Eigen::Index i = 0; i < w.inputs.size(); ++i) w.inputs(i) = rng.normal();
  for (Eigen::Index i = 0; i < w.targets.size(); ++i) w.targets(i) = rng.normal();
  w.step_weights.head(2).setZero();  // feed-in steps
  return w;
}

// The largest of |analytic - numeric| / max(0.01, |analytic| + |numeric|) over all parameters
// (the floor keeps rounding in tiny gradients from counting as error).
double worst_relative_error(const Network& network, const Window& w, const Eigen::MatrixXd* masks) {
  Eigen::VectorXd analytic = Eigen::VectorXd::Zero(network.layout().size);
  window_loss(network, w, masks, &analytic);
  Network probe = network;
  const double step = 1e-6;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < analytic.size(); ++k) {
    const double kept = probe.parameters()(k);
    probe.parameters()(k) = kept + step;
    const double up = window_loss(probe, w, masks);
    probe.parameters()(k) = kept - step;
    const double down = window_loss(probe, w, masks);
    probe.parameters()(k) = kept;
    const double numeric = (up - down) / (2.0 * step);
    worst = std::max(worst, std::abs(analytic(k) - numeric) /
                                std::max(1e-2, std::abs(analytic(k)) + std::abs(numeric)));
  }
  return worst;
}

NetworkShape gradient_shape() { return test::shape_of(3, 4, 5, 4, 2); }

TEST(NetworkGradient, MatchesFiniteDifferences) {
  Network network(gradient_shape());
  network.initialise(7);
  // Random biases too, so that no gate sits at the initialisation's symmetric point.
  core::Rng rng(11);
  for (Eigen::Index k = 0; k < network.parameters().size(); ++k) {
    network.parameters()(k) += 0.3 * rng.normal();
  }
  const Window w = random_window(network.shape(), 9, rng);
  EXPECT_LT(worst_relative_error(network, w, nullptr), 1e-6);
}

TEST(NetworkGradient, MatchesFiniteDifferencesWithDropout) {
  Network network(gradient_shape());
  network.initialise(3);
  core::Rng rng(5);
  const Window w = random_window(network.shape(), 6, rng);
  Eigen::MatrixXd masks(network.shape().dense, 6);
  for (Eigen::Index i = 0; i < masks.size(); ++i) masks(i) = rng.uniform() < 0.5 ? 0.0 : 2.0;
  EXPECT_LT(worst_relative_error(network, w, &masks), 1e-6);
  // The masks matter: the loss with them is not the loss without.
  EXPECT_NE(window_loss(network, w, &masks), window_loss(network, w));
}

TEST(NetworkGradient, FeedInStepsCarryNoLoss) {
  Network network(gradient_shape());
  network.initialise(1);
  core::Rng rng(2);
  Window w = random_window(network.shape(), 5, rng);
  w.step_weights.setZero();
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(network.layout().size);
  EXPECT_EQ(window_loss(network, w, nullptr, &gradient), 0.0);
  EXPECT_EQ(gradient.norm(), 0.0);
}

TEST(NetworkGradient, RejectsAWindowThatDoesNotFitTheShape) {
  Network network(gradient_shape());
  Window w{Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 4), Eigen::VectorXd::Ones(4)};
  EXPECT_THROW(window_loss(network, w), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::forecast
