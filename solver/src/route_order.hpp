// Route-level TSP improvement: 2-opt and or-opt (segments of 1-3 nodes, either direction) on one
// route's free part, first improvement, exact deltas for asymmetric costs via prefix sums of the
// forward and backward leg costs.
#pragma once

#include <vector>

#include "model.hpp"

namespace waverley::solver::internal {

// Lowers the cost of route v (free part `nodes`, cost `*cost`) until no 2-opt or or-opt move
// helps. The node set is kept; with a risk mode every accepted order satisfies it. Returns
// whether the order changed.
bool ImproveRouteOrder(const Model& model, int v, std::vector<int>* nodes, double* cost);

}  // namespace waverley::solver::internal
