// The navigation estimate's error as the vehicle's pilot sees it. The agent flies its EKF's
// estimate, not the truth: GPS, heading and gyro noise pass through the filter into the LOS
// guidance and the PIDs and make the thrusters work against noise, which costs energy (about
// 10-20 % on the trial ASV with its assumed sensors; docs/energy-model.md). The flight model
// reproduces that cost without running the filter: the estimate is the truth plus an error per
// channel [x, y, psi, u, v, r] that is a first-order Gauss-Markov process with the standard
// deviation and correlation time of the real filter's error. Those are measured once per vessel
// by flying the agent's navigator (sensors -> EKF) and pilot on the simulated plant through a
// calibration course (transits with turns, a hold) and comparing estimate and truth.
#pragma once

#include "waverley/energy_model/random.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace waverley::flight {

struct NavigationErrorModel {
  static constexpr int kChannels = 6;  // x, y (m), psi (rad), u, v (m/s), r (rad/s)
  std::array<double, kChannels> std{};
  std::array<double, kChannels> time_constant_s{};
  // Fraction of the course the estimate was measured on, and how long (for the report).
  double measured_s = 0.0;

  bool empty() const;  // no error at all: the pilot flies the truth
};

// Flies the calibration course with the agent's navigator and pilot against the simulated plant
// (the identified vessel, calm water, the simulator's sensors) and fits the model. Deterministic
// for a seed. About 200 s of simulated time.
NavigationErrorModel measure_navigation_error(const protocol::Vessel& vessel,
                                              std::uint64_t seed = 1);

// The model for a vessel, measured on first use and kept for the process (keyed by the vessel's
// JSON text): planning calls it for every matrix and route. Thread-safe.
const NavigationErrorModel& navigation_error_for(const protocol::Vessel& vessel);

// One realisation of the error, advanced at a fixed step (exact discretisation of each process).
class NavigationError {
 public:
  NavigationError(const NavigationErrorModel& model, double step_s, std::uint64_t seed,
                  std::uint64_t stream);
  // Advances one step; returns [x, y, psi, u, v, r] errors.
  const std::array<double, NavigationErrorModel::kChannels>& step();

 private:
  energy::Rng rng_;
  std::array<double, NavigationErrorModel::kChannels> decay_{}, noise_{}, value_{};
  bool active_ = false;
};

}  // namespace waverley::flight
