#include "waverley/forecast/adam.hpp"

#include "waverley/protocol/invalid.hpp"

#include <cmath>
#include <stdexcept>

namespace waverley::forecast {

bool AdamOptions::IsValid(std::string* error) const {
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
    return invalid(error, "learning_rate must be > 0");
  }
  if (!(beta1 >= 0.0 && beta1 < 1.0)) return invalid(error, "beta1 must be in [0, 1)");
  if (!(beta2 >= 0.0 && beta2 < 1.0)) return invalid(error, "beta2 must be in [0, 1)");
  if (!(epsilon > 0.0)) return invalid(error, "epsilon must be > 0");
  return true;
}

Adam::Adam(Eigen::Index size, const AdamOptions& options)
    : options_(options), first_(Eigen::VectorXd::Zero(size)), second_(Eigen::VectorXd::Zero(size)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("adam options: " + error);
}

void Adam::step(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient) {
  if (parameters.size() != first_.size() || gradient.size() != first_.size()) {
    throw std::invalid_argument("adam: parameters and gradient must have the optimiser's size");
  }
  ++steps_;
  const AdamOptions& o = options_;
  first_ = o.beta1 * first_ + (1.0 - o.beta1) * gradient;
  second_ = o.beta2 * second_ + (1.0 - o.beta2) * gradient.cwiseAbs2();
  const double first_correction = 1.0 - std::pow(o.beta1, steps_);
  const double second_correction = 1.0 - std::pow(o.beta2, steps_);
  parameters.array() -= o.learning_rate * (first_.array() / first_correction) /
                        ((second_.array() / second_correction).sqrt() + o.epsilon);
}

}  // namespace waverley::forecast
