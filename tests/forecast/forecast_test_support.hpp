// Data the forecast tests learn from: a known first-order linear system driven by a
// piecewise-constant input, y_{t+1} = a y_t + b u_{t+1}, as a sequence whose step t sees
// [y_t, u_{t+1}] and should predict y_{t+1} (the power model's input pattern, P_k beside
// d_{k+1}).
#pragma once

#include "waverley/core/random.hpp"
#include "waverley/forecast/network.hpp"
#include "waverley/forecast/sequence.hpp"

#include <cstdint>

namespace waverley::forecast::test {

inline constexpr double kA = 0.85;
inline constexpr double kB = 0.4;

inline NetworkShape shape_of(int inputs, int latent, int hidden, int dense, int outputs) {
  NetworkShape s;
  s.inputs = inputs;
  s.latent = latent;
  s.hidden = hidden;
  s.dense = dense;
  s.outputs = outputs;
  return s;
}

inline Sequence linear_system(std::uint64_t seed, int steps) {
  core::Rng rng(seed);
  Sequence s{Eigen::MatrixXd(2, steps), Eigen::MatrixXd(1, steps)};
  double y = 0.0, u = 0.0;
  for (int t = 0; t < steps; ++t) {
    if (t % 25 == 0) u = 2.0 * rng.uniform() - 1.0;  // a new set point every 25 steps
    const double next = kA * y + kB * u;
    s.inputs(0, t) = y;
    s.inputs(1, t) = u;
    s.targets(0, t) = next;
    y = next;
  }
  return s;
}

}  // namespace waverley::forecast::test
