// The predictors' training pairs cut from an agent log, at the model's time step:
//  - power (all modes): step k sees [P_k, d_{k+1} per thruster] and predicts P_{k+1};
//  - motion (autopilot activities only, as the paper trains its nu-LSTM on autopilot data): step k
//  sees
//    [u, v, r, sin psi, cos psi, tau_X, tau_Y, tau_N]_k and predicts [u, v, r]_{k+1}. The heading
//    enters as its sine and cosine, not the wrapped angle, which jumps by 2 pi at +-pi. With wind
//    (the hybrid-wind forecaster), the anemometer's true wind in the body frame [wind_u, wind_v]
//    (the air's velocity over ground, rotated into the hull's axes) is appended: the load the
//    hull feels depends on it;
//  - power residual (the residual forecaster): step k sees [P_k - P^phys_k, d_{k+1}] and predicts
//    P_{k+1} - P^phys_{k+1}, P^phys the physics forecaster's power at the duties (the hotel load
//    plus the vessel's curves, held to the most thruster power seen so far in the log): what the
//    planner's model gets wrong about the power.
// A log whose rows come faster than the step is thinned to one row per step; one coarser than
// the step is refused.
#pragma once

#include "waverley/forecast/log_table.hpp"
#include "waverley/forecast/sequence.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace waverley::forecast {

struct TrainingPairs {
  std::vector<std::string> inputs, outputs;  // feature names, as the model file keeps them
  std::vector<Sequence> sequences;
};

// The predictors' feature names, as the pairs below and a forecaster flying the predictors
// both use them: motion [u, v, r, sin_psi, cos_psi, tau_x, tau_y, tau_n] -> [u, v, r]_next,
// power [P, duty_0_next, ...] -> [P_next].
std::vector<std::string> motion_inputs(bool wind = false);
// The wind's motion inputs (wind_u, wind_v): a wind over ground (east, north) in the body frame
// at heading psi, the transpose of the heading's rotation.
Eigen::Vector2d body_from_earth(const Eigen::Vector2d& earth, double psi);
std::vector<std::string> motion_outputs();
std::vector<std::string> power_inputs(int thrusters);
std::vector<std::string> power_outputs();
// [P_residual, duty_0_next, ...] -> [P_residual_next].
std::vector<std::string> power_residual_inputs(int thrusters);
std::vector<std::string> power_residual_outputs();

// The physics forecaster's thruster power: the curves' at the command, held to the most the
// thrusters were seen to draw (the ESCs' current limit; none seen yet, peak <= 0: the curves').
inline double held_thrust_power_w(double curve_w, double peak_w) {
  return peak_w > 0.0 ? std::min(curve_w, peak_w) : curve_w;
}

// The physics' power model: the hotel load, and the thrusters' power by the vessel's curves at
// the duties (the caller supplies the curves: this library does not model thrusters).
struct PhysicsPower {
  double hotel_w = 0.0;
  std::function<double(const Eigen::VectorXd& duty)> curve_power_w;
};

// Row indices one step_s apart (the first row, then each first row at least step_s after the
// last kept one). Throws waverley::Error when consecutive rows are further apart than 1.5 steps.
std::vector<std::size_t> rows_at_step(const LogTable& log, double step_s);

TrainingPairs power_pairs(const LogTable& log, double step_s);
// One sequence per run of consecutive autopilot rows (transit, returning home, go-to); runs of
// fewer than 3 rows (2 pairs) dropped. With `wind`, rows before the first anemometer sample end a
// run; throws waverley::Error naming the log when it has no wind columns (flown without one).
TrainingPairs motion_pairs(const LogTable& log, double step_s, bool wind = false);
TrainingPairs power_residual_pairs(const LogTable& log, double step_s, const PhysicsPower& physics);

}  // namespace waverley::forecast
