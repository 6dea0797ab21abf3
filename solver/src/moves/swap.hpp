// Swap: customer x of route a and customer y of route b change routes, each at its cheapest
// place in the other route (an edge that survives the removal, or the removed one's gap), when
// the total cost of the two routes falls.
#pragma once

#include <optional>
#include <vector>

#include "placement.hpp"

namespace waverley::solver::internal {

// One side of a swap: the customer leaving a route (its saving) and where the incoming one goes.
struct SwapSide {
  double saving = 0.0;  // cost removed with the leaving customer
  Placement incoming;   // where the other route's customer goes (edge or the gap)
};

// Both sides of a swap, with the change of cost(a) + cost(b).
struct Swap {
  double delta = 0.0;
  Placement y_in_a;
  Placement x_in_b;
};

// Gain and validity: the swap of x (leaving a, side `a`) and y (leaving b, side `b`), or empty
// when x does not fit into b in place of y (route b of cost `cost_b` over `limit_b`). The caller
// checks first that y fits into a (`a.incoming.delta` within what a has left without x): the
// common misfit then costs one placement, not two.
inline std::optional<Swap> SwapOf(const SwapSide& a, const SwapSide& b, double cost_b,
                                  double limit_b) {
  const double delta = a.incoming.delta - a.saving + b.incoming.delta - b.saving;
  if (!(cost_b - b.saving + b.incoming.delta <= limit_b)) return std::nullopt;
  return Swap{delta, a.incoming, b.incoming};
}

// Apply: x (1-based position `i` of `a`) and y (position `j` of `b`) change routes.
inline void ApplySwap(std::vector<int>* a, int i, std::vector<int>* b, int j, const Swap& swap) {
  const int x = (*a)[i - 1];
  const int y = (*b)[j - 1];
  ReplaceWith(a, i, swap.y_in_a, y);
  ReplaceWith(b, j, swap.x_in_b, x);
}

}  // namespace waverley::solver::internal
