// The search's one objective order: more reward first, then less cost. Every comparison of two
// solutions, two candidate moves or two DP values goes through these functions, each caller
// choosing only how much cost difference counts (its slack).
#pragma once

#include <cmath>

namespace waverley::solver::internal {

// Rewards are compared with this relative tolerance so that summation order does not matter
// (sums of the same rewards in another order differ in the last bits).
inline constexpr double kRewardRelTol = 1e-9;
// Whole tours: a cheaper tour must save more than this share of the cost (the elite pool and
// the record; larger than a move's slack so that rounding never flips two equal tours).
inline constexpr double kTourCostRelTol = 1e-9;
// Single moves: an improvement must exceed this share of the route cost, so that the descent
// cannot cycle on rounding noise.
inline constexpr double kMoveCostRelTol = 1e-10;

inline bool RewardGreater(double a, double b) { return a > b + kRewardRelTol * (1.0 + b); }
inline bool RewardEqual(double a, double b) { return !RewardGreater(a, b) && !RewardGreater(b, a); }

// The slack of a move on a route (or routes) of cost `cost`.
inline double MoveSlack(double cost) { return kMoveCostRelTol * (1.0 + std::abs(cost)); }

// (reward_a, cost_a) beats (reward_b, cost_b): more reward, or equal reward and a cost lower by
// more than `cost_slack`.
inline bool BetterRewardThenCost(double reward_a, double cost_a, double reward_b, double cost_b,
                                 double cost_slack) {
  if (RewardGreater(reward_a, reward_b)) return true;
  if (RewardGreater(reward_b, reward_a)) return false;
  return cost_a < cost_b - cost_slack;
}

}  // namespace waverley::solver::internal
