#include "waverley/planner/solve_json.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/solver/solver.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace waverley::planner {
namespace {

using nlohmann::json;

double number_at(const json& value, const std::string& pointer, bool allow_negative) {
  if (!value.is_number()) throw_invalid(pointer, "expected a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw_invalid(pointer, "expected a finite number");
  if (!allow_negative && x < 0.0) throw_invalid(pointer, "expected a number >= 0");
  return x;
}

int node_at(const json& doc, const char* key, int n) {
  const std::string pointer = std::string("/") + key;
  if (!doc.contains(key)) throw_missing(pointer);
  const json& value = doc[key];
  if (!value.is_number_integer()) throw_invalid(pointer, "expected an integer node index");
  const auto i = value.get<long long>();
  if (i < 0 || i >= n) {
    throw_invalid(pointer,
                  "node " + std::to_string(i) + " out of range [0, " + std::to_string(n - 1) + "]");
  }
  return static_cast<int>(i);
}

const json& array_at(const json& doc, const char* key) {
  const std::string pointer = std::string("/") + key;
  if (!doc.contains(key)) throw_missing(pointer);
  if (!doc[key].is_array()) throw_invalid(pointer, "expected an array");
  return doc[key];
}

nlohmann::ordered_json number_json(double x) {
  if (std::floor(x) == x && std::abs(x) < 9e15) return static_cast<long long>(x);
  return x;
}

}  // namespace

solver::Problem parse_matrix_instance(const std::string& text, const std::string& source) {
  // Repeated keys, invalid UTF-8 and deep nesting are refused as for missions.
  const json doc = protocol::parse_json_text(text, source);
  if (!doc.is_object()) throw_invalid("", "expected a JSON object");
  static const std::set<std::string> known = {"start", "end", "rewards", "budgets", "cost"};
  for (const auto& item : doc.items()) {
    if (!known.count(item.key())) throw_invalid("/" + item.key(), "unknown field");
  }
  const json& cost = array_at(doc, "cost");
  const int n = static_cast<int>(cost.size());
  if (n < 1) throw_invalid("/cost", "expected at least one row");
  solver::Problem p;
  p.num_nodes = n;
  p.cost.assign(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const std::string row = "/cost/" + std::to_string(i);
    if (!cost[i].is_array()) throw_invalid(row, "expected an array (matrix row)");
    if (static_cast<int>(cost[i].size()) != n) {
      throw_invalid(row, "expected " + std::to_string(n) + " entries (square matrix), got " +
                             std::to_string(cost[i].size()));
    }
    for (int j = 0; j < n; ++j) {
      const std::string at = row + "/" + std::to_string(j);
      if (i == j) {
        if (!cost[i][j].is_number()) throw_invalid(at, "expected a number");
        continue;  // the diagonal is ignored
      }
      p.cost[static_cast<size_t>(i) * n + j] = number_at(cost[i][j], at, false);
    }
  }
  const json& rewards = array_at(doc, "rewards");
  if (static_cast<int>(rewards.size()) != n) {
    throw_invalid("/rewards", "expected " + std::to_string(n) + " entries (one per node), got " +
                                  std::to_string(rewards.size()));
  }
  for (int i = 0; i < n; ++i) {
    p.rewards.push_back(number_at(rewards[i], "/rewards/" + std::to_string(i), false));
  }
  const int start = node_at(doc, "start", n);
  const int end = node_at(doc, "end", n);
  p.rewards[start] = 0.0;
  p.rewards[end] = 0.0;
  const json& budgets = array_at(doc, "budgets");
  if (budgets.empty()) throw_invalid("/budgets", "expected at least one vehicle budget");
  for (size_t v = 0; v < budgets.size(); ++v) {
    solver::VehicleSpec spec;
    spec.budget = number_at(budgets[v], "/budgets/" + std::to_string(v), true);
    if (spec.budget < 0.0) {
      throw Error(ErrorCode::kInfeasible, "budget must be >= 0", "/budgets/" + std::to_string(v));
    }
    spec.start = start;
    spec.end = end;
    p.vehicles.push_back(spec);
  }
  return p;
}

solver::SolveResult solve_instance(const solver::Problem& problem,
                                   const solver::SolverOptions& options) {
  try {
    return solver::Solve(problem, options);
  } catch (const std::invalid_argument& e) {
    throw Error(ErrorCode::kInvalidField, e.what());
  }
}

nlohmann::ordered_json to_json(const solver::SolveResult& result) {
  nlohmann::ordered_json out;
  out["reward"] = number_json(result.reward);
  out["routes"] = nlohmann::ordered_json::array();
  for (const auto& route : result.routes) out["routes"].push_back(route.nodes);
  out["seconds"] = std::round(result.seconds * 1e4) / 1e4;
  out["status"] = std::string(core::name_of(result.status));
  return out;
}

}  // namespace waverley::planner
