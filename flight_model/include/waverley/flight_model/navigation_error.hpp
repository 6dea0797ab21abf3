// The navigation estimate's error as the vehicle's pilot sees it. The agent flies its EKF's
// estimate, not the truth: GPS, heading and gyro noise pass through the filter into the LOS
// guidance and the PIDs and make the thrusters work against noise, which costs energy (about
// 10-20 % on the trial ASV with its assumed sensors; docs/energy-model.md). The flight model
// reproduces that cost without running the filter: the estimate is the truth plus an error per
// channel [x, y, psi, u, v, r] recorded from the real filter. It is measured once per vessel by
// flying the agent's navigator (sensors -> EKF) and pilot on the simulated plant through a
// calibration course (transits with turns, a hold) several times and comparing estimate and
// truth tick by tick. A flight replays that record from a random offset (a block bootstrap): it
// keeps the error's spectrum and the channels' cross-correlation, which a first-order
// Gauss-Markov fit per channel loses (flown against the closed loop, the fit under-predicted
// the agent's energy by 3.6 % on average and by 7 % in a DP hold; docs/energy-model.md §13).
#pragma once

#include "waverley/energy_model/random.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace waverley::flight {

struct NavigationErrorModel {
  static constexpr int kChannels = 6;  // x, y (m), psi (rad), u, v (m/s), r (rad/s)
  using Sample = std::array<double, kChannels>;
  // The filter's error at every control tick of the calibration flights (step_s apart), once
  // the filter has settled. Replayed when a flight's step is step_s.
  std::vector<Sample> record;
  // Per calibration flight, the error over the first seconds after the filter initialised (from
  // the first GPS fix, about 1.5 m off, with no velocity): what the first leg of a mission flies
  // through, and no later leg does.
  std::vector<std::vector<Sample>> startups;
  double step_s = 0.0;
  // Per channel, the Gauss-Markov fit of the record (for the report, and for flights at another
  // control rate, which cannot replay it).
  std::array<double, kChannels> std{};
  std::array<double, kChannels> time_constant_s{};
  double measured_s = 0.0;  // the record's length

  bool empty() const;  // no error at all: the pilot flies the truth
};

// Flies the calibration course `courses` times (sensor seeds seed, seed + 1, ...) with the
// agent's navigator and pilot against the simulated plant (the identified vessel, calm water,
// the simulator's sensors), records the error and fits it. Deterministic for a seed. About
// 5 minutes of simulated time per course: 6 courses give a record (30 minutes) long enough that
// 128 scenario flights of a few minutes each share few stretches of it.
NavigationErrorModel measure_navigation_error(const protocol::Vessel& vessel,
                                              std::uint64_t seed = 1, int courses = 6);

// The model for a vessel, measured on first use and kept for the process (keyed by the vessel's
// JSON text): planning calls it for every matrix and route. Thread-safe.
const NavigationErrorModel& navigation_error_for(const protocol::Vessel& vessel);

// One realisation of the error, advanced at a fixed step: the record replayed from an offset
// drawn from (seed, stream) when step_s is the record's step, otherwise the Gauss-Markov fit
// (exact discretisation of each process). `from_start`: the flight starts with the filter just
// initialised, so one of the start-up records (drawn too) plays first.
class NavigationError {
 public:
  NavigationError(const NavigationErrorModel& model, double step_s, std::uint64_t seed,
                  std::uint64_t stream, bool from_start = false);
  // Advances one step; returns [x, y, psi, u, v, r] errors.
  const NavigationErrorModel::Sample& step();

 private:
  energy::Rng rng_;
  const std::vector<NavigationErrorModel::Sample>* record_ = nullptr;  // null: the fit
  std::size_t at_ = 0;
  const std::vector<NavigationErrorModel::Sample>* startup_ = nullptr;  // null: none (left)
  std::size_t startup_next_ = 0;
  NavigationErrorModel::Sample decay_{}, noise_{}, value_{};
  bool active_ = false;
};

}  // namespace waverley::flight
