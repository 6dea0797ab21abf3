#include "waverley/forecast/network.hpp"

#include "layer_views.hpp"
#include "waverley/core/random.hpp"
#include "waverley/protocol/invalid.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace waverley::forecast {
namespace {

// Widths above this make a model no vehicle computer steps at 10 Hz, and a typo more likely
// than a design.
constexpr int kMaxWidth = 4096;

bool width_ok(int w) { return w >= 1 && w <= kMaxWidth; }

const NetworkShape& checked(const NetworkShape& shape) {
  std::string error;
  if (!shape.IsValid(&error)) throw std::invalid_argument("network shape: " + error);
  return shape;
}

}  // namespace

bool NetworkShape::IsValid(std::string* error) const {
  if (!width_ok(inputs)) return invalid(error, "inputs must be in [1, 4096]");
  if (!width_ok(latent)) return invalid(error, "latent must be in [1, 4096]");
  if (!width_ok(hidden)) return invalid(error, "hidden must be in [1, 4096]");
  if (!width_ok(dense)) return invalid(error, "dense must be in [1, 4096]");
  if (!width_ok(outputs)) return invalid(error, "outputs must be in [1, 4096]");
  return true;
}

ParameterLayout::ParameterLayout(const NetworkShape& s) {
  Eigen::Index at = 0;
  const auto take = [&at](Eigen::Index count) { return std::exchange(at, at + count); };
  const Eigen::Index gates = 4 * Eigen::Index{s.hidden};
  latent_weights = take(Eigen::Index{s.latent} * s.inputs);
  latent_bias = take(s.latent);
  gate_input_weights = take(gates * s.latent);
  gate_state_weights = take(gates * s.hidden);
  gate_bias = take(gates);
  dense_weights = take(Eigen::Index{s.dense} * s.hidden);
  dense_bias = take(s.dense);
  output_weights = take(Eigen::Index{s.outputs} * s.dense);
  output_bias = take(s.outputs);
  size = at;
}

Network::Network(const NetworkShape& shape)
    : shape_(checked(shape)), layout_(shape_), parameters_(Eigen::VectorXd::Zero(layout_.size)) {}

Network::Network(const NetworkShape& shape, Eigen::VectorXd parameters)
    : shape_(checked(shape)), layout_(shape_), parameters_(std::move(parameters)) {
  if (parameters_.size() != layout_.size) {
    throw std::invalid_argument("network parameters: expected " + std::to_string(layout_.size) +
                                " values for this shape, got " +
                                std::to_string(parameters_.size()));
  }
}

void Network::initialise(std::uint64_t seed) {
  core::Rng rng(seed);
  parameters_.setZero();
  LayerViews<double> v(shape_, layout_, parameters_.data());
  const auto glorot = [&rng](auto&& weights) {
    const double limit = std::sqrt(6.0 / static_cast<double>(weights.rows() + weights.cols()));
    for (Eigen::Index j = 0; j < weights.cols(); ++j) {
      for (Eigen::Index i = 0; i < weights.rows(); ++i) {
        weights(i, j) = limit * (2.0 * rng.uniform() - 1.0);
      }
    }
  };
  glorot(v.latent_weights);
  // Each gate's block on its own, as if it were its own layer.
  for (int gate = 0; gate < 4; ++gate) {
    glorot(v.gate_input_weights.middleRows(gate * shape_.hidden, shape_.hidden));
    glorot(v.gate_state_weights.middleRows(gate * shape_.hidden, shape_.hidden));
  }
  v.gate_bias.segment(shape_.hidden, shape_.hidden).setOnes();
  glorot(v.dense_weights);
  glorot(v.output_weights);
}

}  // namespace waverley::forecast
