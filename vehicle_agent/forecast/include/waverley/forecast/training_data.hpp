// The predictors' training pairs cut from an agent log, at the model's time step:
//  - power (all modes): step k sees [P_k, d_{k+1} per thruster] and predicts P_{k+1};
//  - motion (autopilot activities only, as the paper trains its nu-LSTM on autopilot data): step k
//  sees
//    [u, v, r, sin psi, cos psi, tau_X, tau_Y, tau_N]_k and predicts [u, v, r]_{k+1}. The heading
//    enters as its sine and cosine, not the wrapped angle, which jumps by 2 pi at +-pi.
// A log whose rows come faster than the step is thinned to one row per step; one coarser than
// the step is refused.
#pragma once

#include "waverley/forecast/log_table.hpp"
#include "waverley/forecast/sequence.hpp"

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
std::vector<std::string> motion_inputs();
std::vector<std::string> motion_outputs();
std::vector<std::string> power_inputs(int thrusters);
std::vector<std::string> power_outputs();

// Row indices one step_s apart (the first row, then each first row at least step_s after the
// last kept one). Throws waverley::Error when consecutive rows are further apart than 1.5 steps.
std::vector<std::size_t> rows_at_step(const LogTable& log, double step_s);

TrainingPairs power_pairs(const LogTable& log, double step_s);
// One sequence per run of consecutive autopilot rows (transit, returning home, go-to); runs of
// fewer than 3 rows (2 pairs) dropped.
TrainingPairs motion_pairs(const LogTable& log, double step_s);

}  // namespace waverley::forecast
