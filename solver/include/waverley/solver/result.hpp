// What a solve returns. The status says what is known about the answer (HiGHS style); errors in
// the input are exceptions (std::invalid_argument), never a status.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "waverley/core/enum_names.hpp"
#include "waverley/solver/risk.hpp"

namespace waverley::solver {

enum class SolveStatus {
  kOptimal,     // proven optimal (exact DP, or every reachable customer is visited)
  kFeasible,    // the heuristic stopped on its own (iteration / stagnation limit)
  kTimeLimit,   // the time limit stopped the search; best found so far
  kInfeasible,  // some vehicle cannot complete its fixed prefix and reach its end in budget
};
inline constexpr core::EnumName<SolveStatus> kSolveStatusNames[] = {
    {SolveStatus::kOptimal, "optimal"},
    {SolveStatus::kFeasible, "feasible"},
    {SolveStatus::kTimeLimit, "time_limit"},
    {SolveStatus::kInfeasible, "infeasible"},
};
constexpr const auto& enum_names(SolveStatus) { return kSolveStatusNames; }
const char* StatusName(SolveStatus status);  // "optimal", "feasible", "time_limit", "infeasible"

struct RoutePlan {
  // Full route: start, fixed prefix, chosen customers, end. Empty when the vehicle cannot even go
  // from its start (through its prefix) to its end within budget.
  std::vector<int> nodes;
  double cost = 0.0;      // sum of the legs' costs (cost matrix)
  double reward = 0.0;    // rewards of the customers and prefix nodes on it
  bool has_risk = false;  // risk filled when the problem had a scenario matrix
  RouteRisk risk;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kFeasible;
  std::vector<RoutePlan> routes;  // one per vehicle, in input order
  double reward = 0.0;
  double total_cost = 0.0;
  double upper_bound = 0.0;  // sum of rewards of individually reachable customers
  double seconds = 0.0;
  std::int64_t iterations = 0;  // search iterations, summed over threads
  int threads = 1;
  std::string BriefReport() const;
};

}  // namespace waverley::solver
