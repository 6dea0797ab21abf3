#include "waverley/agent/task_skip.hpp"

#include <algorithm>

namespace waverley::agent {

TaskSkipResult task_skip(const TaskSkipInput& input) {
  TaskSkipResult out;
  if (input.trajectory_length_m > 0.0) {
    const double fraction =
        std::clamp(input.distance_remaining_m / input.trajectory_length_m, 0.0, 1.0);
    out.energy_budget_j = fraction * input.task_energy_j;
  }
  std::vector<SkipCandidate> sorted = input.remaining;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const SkipCandidate& a, const SkipCandidate& b) {
                     return a.predicted_cost_j < b.predicted_cost_j;
                   });
  double e = 0.0, s = 0.0;
  for (const SkipCandidate& task : sorted) {
    if (!(e < out.energy_budget_j)) break;
    e += task.predicted_cost_j;
    s += task.reward;
    ++out.tasks_counted;
    if (s > input.current_reward) {
      out.skip = true;
      break;
    }
  }
  out.energy_counted_j = e;
  out.reward_counted = s;
  return out;
}

}  // namespace waverley::agent
