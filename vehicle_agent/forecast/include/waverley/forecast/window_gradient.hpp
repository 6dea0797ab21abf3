// Back-propagation through time over one window of a sequence: the loss and its gradient with
// respect to every parameter, the LSTM's state starting at zero at the window's first step.
#pragma once

#include "waverley/forecast/network.hpp"

#include <Eigen/Core>

namespace waverley::forecast {

// One window: column t of `inputs` (inputs x T) is step t's input and column t of `targets`
// (outputs x T) what step t should output. `step_weights` (T) weighs each step's squared error:
// 0 for the feed-in steps that only bring the state up, 1 for the rest. `dropout_masks` (dense x
// T, each entry 0 or 1 / (1 - p)), when given, drops dense units as in training.
struct Window {
  Eigen::MatrixXd inputs;
  Eigen::MatrixXd targets;
  Eigen::VectorXd step_weights;
};

// Sum over steps of weight x squared error (summed over outputs). When `gradient` is given
// (parameters-sized), the loss's gradient is added to it.
double window_loss(const Network& network, const Window& window,
                   const Eigen::MatrixXd* dropout_masks = nullptr,
                   Eigen::VectorXd* gradient = nullptr);

}  // namespace waverley::forecast
