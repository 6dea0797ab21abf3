#include <string>
#include <vector>

#include "waverley/solver/solver.hpp"

namespace waverley::solver {

bool CheckSolution(const Problem& problem, const SolveResult& result, std::string* error,
                   double rel_tol) {
  auto fail = [error](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  };
  if (result.routes.size() != problem.vehicles.size()) {
    return fail("expected one route per vehicle");
  }
  std::vector<int> seen(static_cast<size_t>(problem.num_nodes), -1);
  for (size_t v = 0; v < result.routes.size(); ++v) {
    const auto& nodes = result.routes[v].nodes;
    const auto& spec = problem.vehicles[v];
    const std::string at = "route " + std::to_string(v);
    if (nodes.empty()) continue;
    if (nodes.size() < 2) return fail(at + ": a non-empty route needs start and end");
    if (nodes.front() != spec.start) return fail(at + ": does not leave from the start node");
    if (nodes.back() != spec.end) return fail(at + ": does not arrive at the end node");
    for (size_t k = 0; k < spec.fixed_prefix.size(); ++k) {
      if (k + 1 >= nodes.size() - 1 || nodes[k + 1] != spec.fixed_prefix[k]) {
        return fail(at + ": does not follow its fixed prefix");
      }
    }
    double cost = 0.0;
    for (size_t k = 1; k < nodes.size(); ++k) {
      const int i = nodes[k - 1];
      const int j = nodes[k];
      if (j < 0 || j >= problem.num_nodes) return fail(at + ": node out of range");
      cost += problem.Cost(i, j);
      if (k + 1 < nodes.size()) {
        if (seen[j] >= 0) {
          return fail(at + ": node " + std::to_string(j) + " is visited twice");
        }
        seen[j] = static_cast<int>(v);
        for (const auto& other : problem.vehicles) {
          if (j == other.start || j == other.end) {
            return fail(at + ": visits another vehicle's start or end " + std::to_string(j));
          }
        }
      }
    }
    if (cost > spec.budget * (1.0 + rel_tol)) {
      return fail(at + ": cost " + std::to_string(cost) + " exceeds budget " +
                  std::to_string(spec.budget));
    }
  }
  return true;
}

}  // namespace waverley::solver
