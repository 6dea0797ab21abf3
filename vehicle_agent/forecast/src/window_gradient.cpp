#include "waverley/forecast/window_gradient.hpp"

#include "layer_views.hpp"
#include "waverley/forecast/network_step.hpp"

#include <stdexcept>
#include <vector>

namespace waverley::forecast {
namespace {

void check_window(const Network& network, const Window& w, const Eigen::MatrixXd* masks,
                  const Eigen::VectorXd* gradient) {
  const NetworkShape& s = network.shape();
  const Eigen::Index steps = w.inputs.cols();
  if (w.inputs.rows() != s.inputs || w.targets.rows() != s.outputs || w.targets.cols() != steps ||
      w.step_weights.size() != steps) {
    throw std::invalid_argument("window: inputs, targets and step weights do not match the shape");
  }
  if (masks != nullptr && (masks->rows() != s.dense || masks->cols() != steps)) {
    throw std::invalid_argument("window: dropout masks must be dense x steps");
  }
  if (gradient != nullptr && gradient->size() != network.layout().size) {
    throw std::invalid_argument("window: gradient must have one entry per parameter");
  }
}

}  // namespace

double window_loss(const Network& network, const Window& window,
                   const Eigen::MatrixXd* dropout_masks, Eigen::VectorXd* gradient) {
  check_window(network, window, dropout_masks, gradient);
  const NetworkShape& s = network.shape();
  const Eigen::Index steps = window.inputs.cols();
  const Eigen::Index h = s.hidden;
  const Eigen::VectorXd zero_state = Eigen::VectorXd::Zero(h);

  // Forward, keeping every step's values.
  std::vector<StepValues> values(steps, StepValues(s));
  double loss = 0.0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Eigen::VectorXd& previous_hidden = t > 0 ? values[t - 1].hidden : zero_state;
    const Eigen::VectorXd& previous_cell = t > 0 ? values[t - 1].cell : zero_state;
    network_step(network, window.inputs.col(t), previous_hidden, previous_cell,
                 dropout_masks != nullptr ? dropout_masks->col(t).data() : nullptr, values[t]);
    loss += window.step_weights(t) * (values[t].output - window.targets.col(t)).squaredNorm();
  }
  if (gradient == nullptr) return loss;

  // Backward through time.
  const auto p = views_of(network);
  LayerViews<double> d(s, network.layout(), gradient->data());
  Eigen::VectorXd d_hidden_next = Eigen::VectorXd::Zero(h);  // from step t + 1's gates
  Eigen::VectorXd d_cell_next = Eigen::VectorXd::Zero(h);
  Eigen::VectorXd d_output(s.outputs), d_dense(s.dense), d_hidden(h), d_cell(h), d_gates(4 * h),
      d_latent(s.latent), dropped(s.dense);
  for (Eigen::Index t = steps - 1; t >= 0; --t) {
    const StepValues& now = values[t];
    const Eigen::VectorXd& previous_hidden = t > 0 ? values[t - 1].hidden : zero_state;
    const Eigen::VectorXd& previous_cell = t > 0 ? values[t - 1].cell : zero_state;

    d_output = 2.0 * window.step_weights(t) * (now.output - window.targets.col(t));
    dropped = now.dense;
    if (dropout_masks != nullptr) dropped.array() *= dropout_masks->col(t).array();
    d.output_weights.noalias() += d_output * dropped.transpose();
    d.output_bias += d_output;

    d_dense.noalias() = p.output_weights.transpose() * d_output;
    if (dropout_masks != nullptr) d_dense.array() *= dropout_masks->col(t).array();
    d_dense.array() *= 1.0 - now.dense.array().square();
    d.dense_weights.noalias() += d_dense * now.hidden.transpose();
    d.dense_bias += d_dense;

    d_hidden.noalias() = p.dense_weights.transpose() * d_dense;
    d_hidden += d_hidden_next;
    const auto i = now.gates.segment(0, h).array();
    const auto f = now.gates.segment(h, h).array();
    const auto g = now.gates.segment(2 * h, h).array();
    const auto o = now.gates.segment(3 * h, h).array();
    d_cell = d_hidden.array() * o * (1.0 - now.cell_tanh.array().square()) + d_cell_next.array();
    d_gates.segment(0, h) = d_cell.array() * g * i * (1.0 - i);
    d_gates.segment(h, h) = d_cell.array() * previous_cell.array() * f * (1.0 - f);
    d_gates.segment(2 * h, h) = d_cell.array() * i * (1.0 - g.square());
    d_gates.segment(3 * h, h) = d_hidden.array() * now.cell_tanh.array() * o * (1.0 - o);

    d.gate_input_weights.noalias() += d_gates * now.latent.transpose();
    d.gate_state_weights.noalias() += d_gates * previous_hidden.transpose();
    d.gate_bias += d_gates;
    d_hidden_next.noalias() = p.gate_state_weights.transpose() * d_gates;
    d_cell_next = d_cell.array() * f;

    d_latent.noalias() = p.gate_input_weights.transpose() * d_gates;
    d_latent.array() *= 1.0 - now.latent.array().square();
    d.latent_weights.noalias() += d_latent * window.inputs.col(t).transpose();
    d.latent_bias += d_latent;
  }
  return loss;
}

}  // namespace waverley::forecast
