// Adam (Kingma & Ba 2015) over one parameter vector, with the bias-corrected moments.
#pragma once

#include <Eigen/Core>

#include <string>

namespace waverley::forecast {

struct AdamOptions {
  double learning_rate = 3e-3;  // step size, > 0
  double beta1 = 0.9;           // first moment's decay, [0, 1)
  double beta2 = 0.999;         // second moment's decay, [0, 1)
  double epsilon = 1e-8;        // added to sqrt(v), > 0

  bool IsValid(std::string* error) const;
};

class Adam {
 public:
  Adam(Eigen::Index size, const AdamOptions& options);

  // parameters -= lr * m_hat / (sqrt(v_hat) + eps), with the moments updated by `gradient`.
  void step(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient);
  int steps() const { return steps_; }

 private:
  AdamOptions options_;
  Eigen::VectorXd first_, second_;
  int steps_ = 0;
};

}  // namespace waverley::forecast
