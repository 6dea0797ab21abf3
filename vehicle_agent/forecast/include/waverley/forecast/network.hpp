// The forecaster's network, laid out as the paper's Figs. 8 and 9: a fully connected latent
// layer (tanh), one LSTM layer, a fully connected layer (tanh) with dropout while training, and
// a linear output. It maps a sequence of input vectors to a sequence of outputs, one per step,
// carrying the LSTM's state (h, c) from step to step.
//
// All parameters live in one vector, so that Adam, the finite-difference gradient check and the
// model file see one array; the layers are column-major views into it (ParameterLayout).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace waverley::forecast {

struct NetworkShape {
  int inputs = 1;   // features per step, >= 1
  int latent = 16;  // the latent layer's width, >= 1
  int hidden = 32;  // the LSTM's state size, >= 1
  int dense = 16;   // the dense layer's width, >= 1
  int outputs = 1;  // values per step, >= 1

  bool IsValid(std::string* error) const;
  bool operator==(const NetworkShape&) const = default;
};

// Where each layer sits in the parameter vector. The LSTM's gates are stacked in the order
// input, forget, cell, output (i, f, g, o), each `hidden` rows.
struct ParameterLayout {
  explicit ParameterLayout(const NetworkShape& shape);

  Eigen::Index latent_weights, latent_bias;    // latent x inputs, latent
  Eigen::Index gate_input_weights;             // 4 hidden x latent
  Eigen::Index gate_state_weights, gate_bias;  // 4 hidden x hidden, 4 hidden
  Eigen::Index dense_weights, dense_bias;      // dense x hidden, dense
  Eigen::Index output_weights, output_bias;    // outputs x dense, outputs
  Eigen::Index size;                           // parameters in all
};

class Network {
 public:
  // All parameters zero. Throws std::invalid_argument on an invalid shape.
  explicit Network(const NetworkShape& shape);
  // Throws std::invalid_argument unless `parameters` has ParameterLayout(shape).size entries.
  Network(const NetworkShape& shape, Eigen::VectorXd parameters);

  // Glorot-uniform weights and zero biases, except the forget gate's bias at 1 (Jozefowicz et
  // al. 2015: the state is kept by default early in training), drawn from `seed`.
  void initialise(std::uint64_t seed);

  const NetworkShape& shape() const { return shape_; }
  const ParameterLayout& layout() const { return layout_; }
  const Eigen::VectorXd& parameters() const { return parameters_; }
  Eigen::VectorXd& parameters() { return parameters_; }

 private:
  NetworkShape shape_;
  ParameterLayout layout_;
  Eigen::VectorXd parameters_;
};

}  // namespace waverley::forecast
