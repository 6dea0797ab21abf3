// Exact TOP by subset dynamic programming on a Model (no risk constraint).
#pragma once

#include "model.hpp"
#include "tour.hpp"

namespace waverley::solver::internal {

// The DP's memory is 2^k * k doubles for k customers: 20 is 160 MB, the most we allow.
inline constexpr int kMaxExactCustomers = 20;

// Optimal tour: most reward, then least total cost among the subsets chosen. Requires
// model.customers().size() <= kMaxExactCustomers.
Tour ExactTour(const Model& model);

}  // namespace waverley::solver::internal
