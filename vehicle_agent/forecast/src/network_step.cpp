#include "waverley/forecast/network_step.hpp"

#include "layer_views.hpp"

namespace waverley::forecast {
namespace {

template <typename Block>
void sigmoid_in_place(Block&& values) {
  values = 1.0 / (1.0 + (-values).exp());
}

}  // namespace

StepValues::StepValues(const NetworkShape& s)
    : latent(s.latent),
      gates(4 * s.hidden),
      cell(s.hidden),
      cell_tanh(s.hidden),
      hidden(s.hidden),
      dense(s.dense),
      output(s.outputs) {}

void network_step(const Network& network, const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& previous_hidden,
                  const Eigen::Ref<const Eigen::VectorXd>& previous_cell,
                  const double* dropout_mask, StepValues& out) {
  const auto v = views_of(network);
  const Eigen::Index h = network.shape().hidden;
  out.latent.noalias() = v.latent_weights * x;
  out.latent += v.latent_bias;
  out.latent = out.latent.array().tanh();

  out.gates.noalias() = v.gate_input_weights * out.latent;
  out.gates.noalias() += v.gate_state_weights * previous_hidden;
  out.gates += v.gate_bias;
  sigmoid_in_place(out.gates.head(2 * h).array());                           // i, f
  out.gates.segment(2 * h, h) = out.gates.segment(2 * h, h).array().tanh();  // g
  sigmoid_in_place(out.gates.tail(h).array());                               // o

  const auto i = out.gates.segment(0, h).array();
  const auto f = out.gates.segment(h, h).array();
  const auto g = out.gates.segment(2 * h, h).array();
  const auto o = out.gates.segment(3 * h, h).array();
  out.cell = f * previous_cell.array() + i * g;
  out.cell_tanh = out.cell.array().tanh();
  out.hidden = o * out.cell_tanh.array();

  out.dense.noalias() = v.dense_weights * out.hidden;
  out.dense += v.dense_bias;
  out.dense = out.dense.array().tanh();
  if (dropout_mask != nullptr) {
    const Eigen::Map<const Eigen::VectorXd> mask(dropout_mask, out.dense.size());
    out.output.noalias() = v.output_weights * out.dense.cwiseProduct(mask);
  } else {
    out.output.noalias() = v.output_weights * out.dense;
  }
  out.output += v.output_bias;
}

NetworkStepper::NetworkStepper(const Network& network)
    : network_(&network),
      values_(network.shape()),
      hidden_(Eigen::VectorXd::Zero(network.shape().hidden)),
      cell_(Eigen::VectorXd::Zero(network.shape().hidden)) {}

void NetworkStepper::reset() {
  hidden_.setZero();
  cell_.setZero();
}

const Eigen::VectorXd& NetworkStepper::step(const Eigen::Ref<const Eigen::VectorXd>& x) {
  network_step(*network_, x, hidden_, cell_, nullptr, values_);
  hidden_ = values_.hidden;
  cell_ = values_.cell;
  return values_.output;
}

void NetworkStepper::set_state(const Eigen::Ref<const Eigen::VectorXd>& hidden,
                               const Eigen::Ref<const Eigen::VectorXd>& cell) {
  hidden_ = hidden;
  cell_ = cell;
}

}  // namespace waverley::forecast
