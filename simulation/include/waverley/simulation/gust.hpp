// Wind-speed gusts as a first-order Gauss-Markov (Ornstein-Uhlenbeck) process
//   dV = -(V - V_mean) / T dt + sqrt(2 / T) sigma dW,
// whose stationary distribution is N(V_mean, sigma^2) and whose autocorrelation is
// exp(-|lag| / T). It is advanced with the exact discretisation over a fixed step h,
//   V' = V_mean + (V - V_mean) e^(-h/T) + sigma sqrt(1 - e^(-2h/T)) z,   z ~ N(0, 1),
// so its statistics do not depend on the step. The process starts in its stationary
// distribution (no spin-up). The speed handed out is clipped at 0 (air does not blow backwards
// along the mean direction); the underlying process is not, so that its mean and std stay the
// documented ones (the clipped speed's differ when sigma is comparable to V_mean).
#pragma once

#include "waverley/energy_model/random.hpp"

#include <cstdint>

namespace waverley::simulation {

class GustProcess {
 public:
  // `std_mps` = 0 gives the constant mean; `time_constant_s` > 0, `step_s` > 0.
  GustProcess(double mean_mps, double std_mps, double time_constant_s, double step_s,
              std::uint64_t seed, std::uint64_t stream);

  // Advances one step and returns the new (clipped) speed.
  double step();
  double speed_mps() const { return value_ > 0.0 ? value_ : 0.0; }
  double unclipped_mps() const { return value_; }
  double mean_mps() const { return mean_; }

 private:
  energy::Rng rng_;
  double mean_;
  double decay_;  // e^(-h/T)
  double noise_;  // sigma sqrt(1 - e^(-2h/T))
  double value_;
};

}  // namespace waverley::simulation
