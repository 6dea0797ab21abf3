// The layers of a parameter vector as Eigen views: read-only over the network's parameters, or
// writable over a gradient of the same layout.
#pragma once

#include "waverley/forecast/network.hpp"

#include <Eigen/Core>

#include <type_traits>

namespace waverley::forecast {

template <typename Scalar>  // double (a gradient) or const double (the parameters)
struct LayerViews {
  using Matrix = Eigen::Map<
      std::conditional_t<std::is_const_v<Scalar>, const Eigen::MatrixXd, Eigen::MatrixXd>>;
  using Vector = Eigen::Map<
      std::conditional_t<std::is_const_v<Scalar>, const Eigen::VectorXd, Eigen::VectorXd>>;

  LayerViews(const NetworkShape& s, const ParameterLayout& l, Scalar* data)
      : latent_weights(data + l.latent_weights, s.latent, s.inputs),
        latent_bias(data + l.latent_bias, s.latent),
        gate_input_weights(data + l.gate_input_weights, 4 * s.hidden, s.latent),
        gate_state_weights(data + l.gate_state_weights, 4 * s.hidden, s.hidden),
        gate_bias(data + l.gate_bias, 4 * s.hidden),
        dense_weights(data + l.dense_weights, s.dense, s.hidden),
        dense_bias(data + l.dense_bias, s.dense),
        output_weights(data + l.output_weights, s.outputs, s.dense),
        output_bias(data + l.output_bias, s.outputs) {}

  Matrix latent_weights;
  Vector latent_bias;
  Matrix gate_input_weights, gate_state_weights;
  Vector gate_bias;
  Matrix dense_weights;
  Vector dense_bias;
  Matrix output_weights;
  Vector output_bias;
};

inline LayerViews<const double> views_of(const Network& network) {
  return {network.shape(), network.layout(), network.parameters().data()};
}

}  // namespace waverley::forecast
