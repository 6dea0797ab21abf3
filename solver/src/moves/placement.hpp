// Where a node goes into a route, shared by the moves that take one node out of a route and put
// another in (exchange, swap): the three cheapest insertion edges of the incoming node, and the
// choice between one of them and the gap the outgoing node leaves.
#pragma once

#include <optional>
#include <vector>

#include "../model.hpp"

namespace waverley::solver::internal {

// The three cheapest insertion edges of one node into one route. Removing one customer kills at
// most two edges (the ones on either side of it), so one of three always survives.
struct CheapestEdges {
  double delta[3] = {kInf, kInf, kInf};
  int edge[3] = {-1, -1, -1};

  void Offer(double d, int e) {
    if (d >= delta[2]) return;
    int k = 2;
    while (k > 0 && d < delta[k - 1]) {
      delta[k] = delta[k - 1];
      edge[k] = edge[k - 1];
      --k;
    }
    delta[k] = d;
    edge[k] = e;
  }
};

// The insertion of a node into a route from which the customer at 1-based position `removed`
// leaves: its added cost, and either an edge of the old sequence (edge e joins positions e and
// e + 1, start = 0) or, when `edge` is empty, the gap prev -> next that the removal creates.
struct Placement {
  double delta = kInf;
  std::optional<int> edge;
};

// The cheaper of the best surviving edge of `edges` and the gap (added cost `gap_delta`) left by
// the customer at position `removed`. The gap wins only when strictly cheaper.
inline Placement PlaceAfterRemoval(const CheapestEdges& edges, int removed, double gap_delta) {
  for (int k = 0; k < 3; ++k) {
    const int e = edges.edge[k];
    if (e >= 0 && e != removed - 1 && e != removed) {
      if (gap_delta < edges.delta[k]) return {gap_delta, std::nullopt};
      return {edges.delta[k], e};
    }
  }
  if (gap_delta < kInf) return {gap_delta, std::nullopt};
  return {};
}

// Applies a Placement: the customer at 1-based position `removed` of `nodes` leaves and `node`
// takes the place `at` describes (edge indices refer to the sequence before the removal).
inline void ReplaceWith(std::vector<int>* nodes, int removed, const Placement& at, int node) {
  if (!at.edge) {
    (*nodes)[removed - 1] = node;
    return;
  }
  nodes->erase(nodes->begin() + (removed - 1));
  // Edge e sat between positions e and e + 1 of the old sequence; beyond the removed position
  // (index removed - 1) the edges shift down by one.
  const int e = *at.edge > removed - 1 ? *at.edge - 1 : *at.edge;
  nodes->insert(nodes->begin() + e, node);
}

}  // namespace waverley::solver::internal
