#include "waverley/solver/result.hpp"

#include <cstdio>

namespace waverley::solver {

const char* StatusName(SolveStatus status) { return core::name_of(status).data(); }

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
