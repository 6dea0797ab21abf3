// Alg. 1 (task skip) against hand-worked examples. In each: E'_t = (S_bc / S_ac) E_t, the
// remaining tasks sorted by predicted cost, then "while e < E'_t: e += cost, s += reward,
// skip if s > s_t".
#include "waverley/agent/task_skip.hpp"

#include <gtest/gtest.h>

namespace waverley::agent {
namespace {

// Remaining tasks A (150 J, reward 2), B (80 J, 1), C (300 J, 4), listed unsorted.
TaskSkipInput example(double current_reward) {
  TaskSkipInput in;
  in.task_energy_j = 400.0;        // E_t
  in.distance_remaining_m = 30.0;  // S_bc
  in.trajectory_length_m = 60.0;   // S_ac  -> E'_t = 30/60 * 400 = 200 J
  in.current_reward = current_reward;
  in.remaining = {{150.0, 2.0}, {80.0, 1.0}, {300.0, 4.0}};
  return in;
}

// s_t = 5. Sorted: B 80, A 150, C 300.
//   e = 0   < 200: take B -> e = 80,  s = 1  (1 <= 5)
//   e = 80  < 200: take A -> e = 230, s = 3  (3 <= 5)
//   e = 230 >= 200: stop. s never exceeded 5 -> keep the task.
TEST(TaskSkip, KeepsWhenTheAffordableTasksAreWorthLess) {
  const TaskSkipResult r = task_skip(example(5.0));
  EXPECT_FALSE(r.skip);
  EXPECT_DOUBLE_EQ(r.energy_budget_j, 200.0);
  EXPECT_DOUBLE_EQ(r.energy_counted_j, 230.0);
  EXPECT_DOUBLE_EQ(r.reward_counted, 3.0);
  EXPECT_EQ(r.tasks_counted, 2);
}

// s_t = 2.5: after B (s = 1) and A (s = 3 > 2.5) -> skip.
TEST(TaskSkip, SkipsWhenCheaperTasksAreWorthMore) {
  const TaskSkipResult r = task_skip(example(2.5));
  EXPECT_TRUE(r.skip);
  EXPECT_DOUBLE_EQ(r.energy_counted_j, 230.0);
  EXPECT_DOUBLE_EQ(r.reward_counted, 3.0);
  EXPECT_EQ(r.tasks_counted, 2);
}

// The loop test comes before a task is taken: A carries e from 80 to 230, past E'_t = 200, and
// its reward still counts. With A's reward 5 and s_t = 5: B (s = 1), A (s = 6 > 5) -> skip.
TEST(TaskSkip, TheTaskThatCrossesTheBudgetStillCounts) {
  TaskSkipInput in = example(5.0);
  in.remaining[0].reward = 5.0;
  const TaskSkipResult r = task_skip(in);
  EXPECT_TRUE(r.skip);
  EXPECT_DOUBLE_EQ(r.reward_counted, 6.0);
}

// Sorting matters. s_t = 3.5, listed C, A, B: taken as listed, C alone (e = 300, s = 4 > 3.5)
// would skip at once. Sorted: B (e = 80, s = 1), A (e = 230, s = 3), stop -> keep.
// And with s_t = 3 == s nothing "exceeds": keep.
TEST(TaskSkip, CandidatesAreTakenCheapestFirst) {
  TaskSkipInput in = example(3.5);
  in.remaining = {{300.0, 4.0}, {150.0, 2.0}, {80.0, 1.0}};
  EXPECT_FALSE(task_skip(in).skip);
  EXPECT_FALSE(task_skip(example(3.0)).skip);  // equal is not greater
}

// Near the end of the task (S_bc/S_ac = 0.05): E'_t = 20 J. s_t = 0.5.
//   e = 0 < 20: take B -> e = 80, s = 1 > 0.5 -> skip (the cheapest task alone is worth more).
// At the very end (S_bc = 0): E'_t = 0, the loop never starts: keep.
TEST(TaskSkip, BudgetScalesWithTheDistanceLeft) {
  TaskSkipInput in = example(0.5);
  in.distance_remaining_m = 3.0;
  TaskSkipResult r = task_skip(in);
  EXPECT_DOUBLE_EQ(r.energy_budget_j, 20.0);
  EXPECT_TRUE(r.skip);
  EXPECT_EQ(r.tasks_counted, 1);

  in.distance_remaining_m = 0.0;
  r = task_skip(in);
  EXPECT_DOUBLE_EQ(r.energy_budget_j, 0.0);
  EXPECT_FALSE(r.skip);
  EXPECT_EQ(r.tasks_counted, 0);

  in.trajectory_length_m = 0.0;  // degenerate trajectory
  EXPECT_FALSE(task_skip(in).skip);
}

// No tasks left after the current one: nothing to gain by skipping.
TEST(TaskSkip, NothingRemaining) {
  TaskSkipInput in = example(0.0);
  in.remaining.clear();
  EXPECT_FALSE(task_skip(in).skip);
}

}  // namespace
}  // namespace waverley::agent
