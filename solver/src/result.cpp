#include "waverley/solver/result.hpp"

#include <cstdio>

namespace waverley::solver {

const char* StatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kFeasible:
      return "feasible";
    case SolveStatus::kTimeLimit:
      return "time_limit";
    case SolveStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

std::string SolveResult::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "status %s, reward %.6g (upper bound %.6g), cost %.6g, %lld iterations, "
                "%d thread(s), %.3f s",
                StatusName(status), reward, upper_bound, total_cost,
                static_cast<long long>(iterations), threads, seconds);
  return buf;
}

}  // namespace waverley::solver
