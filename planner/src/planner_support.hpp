// Small helpers shared by planning and replanning. Private to planner/src.
#pragma once

#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/solver/result.hpp"
#include "waverley/solver/risk.hpp"

#include <chrono>

namespace waverley::planner::detail {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The mission's risk options in the solver's terms (solver/ depends on no other module).
solver::RiskOptions risk_options(const protocol::RiskOptions& risk);
// The solver's status in the plan document's terms.
protocol::SolveStatus plan_status(solver::SolveStatus status);

}  // namespace waverley::planner::detail
