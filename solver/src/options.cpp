#include <cmath>
#include <string>

#include "exact.hpp"
#include "waverley/solver/options.hpp"

namespace waverley::solver {

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!std::isfinite(time_limit_seconds)) return fail("time_limit_seconds: must be finite");
  if (threads < 0) return fail("threads: must be >= 0");
  if (max_iterations < 0) return fail("max_iterations: must be >= 0");
  if (epoch_iterations <= 0) return fail("epoch_iterations: must be > 0");
  if (exact_max_customers < 0 || exact_max_customers > internal::kMaxExactCustomers) {
    return fail("exact_max_customers: must be in [0, " +
                std::to_string(internal::kMaxExactCustomers) + "]");
  }
  if (time_limit_seconds <= 0.0 && max_iterations == 0 && stagnation_iterations < 0) {
    return fail("time_limit_seconds: no time, iteration or stagnation limit would stop the search");
  }
  return risk.IsValid(error);
}

}  // namespace waverley::solver
