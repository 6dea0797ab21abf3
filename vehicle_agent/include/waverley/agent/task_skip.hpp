// The task-skip heuristic of the paper (Alg. 1), as SPEC §3 states it. When the current task's
// survival falls below delta_t, is the current task still worth its energy?
//   E'_t = (S_bc / S_ac) · E_t    (S_bc: distance remaining on the task's predicted trajectory,
//                                   S_ac: that trajectory's total length, E_t: task energy so far)
//   sort the plan's remaining tasks (after the current one) by predicted cost ascending;
//   e = 0, s = 0; while e < E'_t: take the next task, e += its cost, s += its reward,
//                                 if s > s_t: skip (true)
//   keep (false) when the tasks run out first or e reaches E'_t.
// The while condition is tested before a task is taken, so the task that carries e past E'_t
// still counts its reward (the loop as written in the paper).
#pragma once

#include <vector>

namespace waverley::agent {

struct SkipCandidate {
  double predicted_cost_j = 0.0;  // the plan's expected energy of the task (its leg mean)
  double reward = 0.0;
};

struct TaskSkipInput {
  double task_energy_j = 0.0;            // E_t
  double distance_remaining_m = 0.0;     // S_bc
  double trajectory_length_m = 0.0;      // S_ac
  double current_reward = 0.0;           // s_t
  std::vector<SkipCandidate> remaining;  // the tasks after the current one, any order
};

struct TaskSkipResult {
  bool skip = false;
  double energy_budget_j = 0.0;   // E'_t
  double energy_counted_j = 0.0;  // e when the loop stopped
  double reward_counted = 0.0;    // s when the loop stopped
  int tasks_counted = 0;
};

// S_ac <= 0 (a degenerate trajectory) gives E'_t = 0: nothing can be afforded, keep the task.
TaskSkipResult task_skip(const TaskSkipInput& input);

}  // namespace waverley::agent
