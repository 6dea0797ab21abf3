// One step of the network: the code that inference runs each tick and that training runs at
// every step of a window before back-propagating through it, so that the two cannot disagree.
#pragma once

#include "waverley/forecast/network.hpp"

#include <Eigen/Core>

namespace waverley::forecast {

// The values one step computes, kept for back-propagation (training) or reused as the
// workspace of the next step (inference). Sized once for a shape: a step allocates nothing.
struct StepValues {
  explicit StepValues(const NetworkShape& shape);

  Eigen::VectorXd latent;  // tanh(W_l x + b_l)
  Eigen::VectorXd gates;   // i, f, g, o after their activations (4 hidden)
  Eigen::VectorXd cell;    // c
  Eigen::VectorXd cell_tanh;
  Eigen::VectorXd hidden;  // h = o * tanh(c)
  Eigen::VectorXd dense;   // tanh(W_d h + b_d), before dropout
  Eigen::VectorXd output;  // W_o (dense * mask) + b_o
};

// x (inputs) and the previous (h, c) -> `out`. `dropout_mask` (dense; each 0 or 1 / (1 - p)) is
// applied to the dense layer when given; inference passes none.
void network_step(const Network& network, const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& previous_hidden,
                  const Eigen::Ref<const Eigen::VectorXd>& previous_cell,
                  const double* dropout_mask, StepValues& out);

// The network run one step at a time from a zero state, as the vehicle runs it: no allocation
// after construction. The network must outlive the stepper.
class NetworkStepper {
 public:
  explicit NetworkStepper(const Network& network);

  void reset();  // h = c = 0
  // One step; the returned outputs stay valid until the next step().
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& x);

  const Eigen::VectorXd& hidden() const { return hidden_; }
  const Eigen::VectorXd& cell() const { return cell_; }
  // Sets the state (h, c), e.g. to branch a forecast off the current state and restore it.
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& hidden,
                 const Eigen::Ref<const Eigen::VectorXd>& cell);

 private:
  const Network* network_;
  StepValues values_;
  Eigen::VectorXd hidden_, cell_;
};

}  // namespace waverley::forecast
