#include "waverley/simulation/gust.hpp"

#include <cmath>
#include <stdexcept>

namespace waverley::simulation {

GustProcess::GustProcess(double mean_mps, double std_mps, double time_constant_s, double step_s,
                         std::uint64_t seed, std::uint64_t stream)
    : rng_(seed, stream), mean_(mean_mps) {
  if (!(std::isfinite(mean_mps) && std::isfinite(std_mps) && std_mps >= 0.0 &&
        time_constant_s > 0.0 && std::isfinite(time_constant_s) && step_s > 0.0)) {
    throw std::invalid_argument("GustProcess: need finite mean, std >= 0, time constant > 0");
  }
  decay_ = std::exp(-step_s / time_constant_s);
  noise_ = std_mps * std::sqrt(1.0 - decay_ * decay_);
  // Stationary start; no draw at all when there are no gusts.
  value_ = std_mps > 0.0 ? mean_ + std_mps * rng_.normal() : mean_;
}

double GustProcess::step() {
  if (noise_ > 0.0) value_ = mean_ + (value_ - mean_) * decay_ + noise_ * rng_.normal();
  return speed_mps();
}

}  // namespace waverley::simulation
