// Relocate: a customer x leaves route a and goes to its cheapest edge of route b, when the total
// cost of the two routes falls (it frees budget in a for later insertions).
#pragma once

#include <optional>
#include <vector>

#include "placement.hpp"

namespace waverley::solver::internal {

struct Relocation {
  double delta = 0.0;  // change of cost(a) + cost(b)
  Placement to_b;      // x's edge in b and its added cost there
};

// Gain: x, whose removal saves `saving` in a, goes to the cheapest of `x_into_b`. Validity: empty
// when route b (cost `cost_b`) would exceed `limit_b`.
inline std::optional<Relocation> RelocationOf(const CheapestEdges& x_into_b, double saving,
                                              double cost_b, double limit_b) {
  const double dx = x_into_b.delta[0];
  if (!(cost_b + dx <= limit_b)) return std::nullopt;
  return Relocation{dx - saving, Placement{dx, x_into_b.edge[0]}};
}

// Apply: the customer at 1-based position `position` of `from` moves to edge `*to_b.edge` of
// `to`.
inline void ApplyRelocation(std::vector<int>* from, std::vector<int>* to, int position,
                            const Placement& to_b) {
  const int x = (*from)[position - 1];
  from->erase(from->begin() + (position - 1));
  to->insert(to->begin() + *to_b.edge, x);
}

}  // namespace waverley::solver::internal
