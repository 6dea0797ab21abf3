// Exact TOP by subset dynamic programming on a Model (no risk constraint).
#pragma once

#include "model.hpp"
#include "tour.hpp"

namespace waverley::solver::internal {

// Optimal tour: most reward, then least total cost among the subsets chosen. Requires
// model.customers().size() <= 20 (memory 2^k * k doubles).
Tour ExactTour(const Model& model);

}  // namespace waverley::solver::internal
