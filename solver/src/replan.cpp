#include "waverley/solver/replan.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "waverley/solver/risk.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

// A replan's automatic stagnation stop: max(kMinReplanStagnation, kReplanStagnationPerNode *
// nodes) iterations. Far below the initial planning's (solve.cpp), since the search starts from
// the previous plan's remaining route.
constexpr std::int64_t kMinReplanStagnation = 100;
constexpr std::int64_t kReplanStagnationPerNode = 10;

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

void CheckNodes(const std::vector<int>& nodes, int n, const char* field) {
  for (size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k] < 0 || nodes[k] >= n) {
      Fail(std::string(field) + "[" + std::to_string(k) + "]: node out of range");
    }
  }
}

}  // namespace

bool ReplanRequest::IsValid(int num_nodes, int num_vehicles, std::string* error) const {
  try {
    if (vehicle < 0 || vehicle >= num_vehicles) Fail("vehicle: out of range");
    CheckNodes(completed, num_nodes, "completed");
    CheckNodes(skipped, num_nodes, "skipped");
    if (location_node >= num_nodes) Fail("location_node: out of range");
    if (location_node < 0) {
      if (static_cast<int>(location_cost.size()) != num_nodes) {
        Fail("location_cost: expected one cost per node of the previous problem (" +
             std::to_string(num_nodes) + ")");
      }
      for (size_t j = 0; j < location_cost.size(); ++j) {
        if (!std::isfinite(location_cost[j]) || location_cost[j] < 0.0) {
          Fail("location_cost[" + std::to_string(j) + "]: must be finite and >= 0");
        }
      }
    }
    if (!std::isfinite(energy_consumed) || energy_consumed < 0.0) {
      Fail("energy_consumed: must be finite and >= 0");
    }
    if (budget_mode == ReplanBudget::kBatteryMinusReserve &&
        (!std::isfinite(battery_capacity) || battery_capacity <= 0.0 || !std::isfinite(reserve) ||
         reserve < 0.0)) {
      Fail("battery_capacity / reserve: capacity must be > 0 and reserve >= 0");
    }
  } catch (const std::invalid_argument& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
  return true;
}

namespace {

void CheckReplanInputs(const Problem& previous,
                       const std::vector<std::vector<int>>& previous_routes,
                       const ReplanRequest& request) {
  std::string why;
  if (!previous.IsValid(&why)) Fail("previous problem: " + why);
  const int n = previous.num_nodes;
  const int nv = static_cast<int>(previous.vehicles.size());
  if (!request.IsValid(n, nv, &why)) Fail(why);
  if (static_cast<int>(previous_routes.size()) != nv) {
    Fail("previous_routes: expected one route per vehicle");
  }
  for (const auto& r : previous_routes) CheckNodes(r, n, "previous_routes");
}

// Which previous nodes stay as tasks: not a start or end, not completed or skipped, not the
// location, and (by default) not another vehicle's.
std::vector<char> KeptTasks(const Problem& previous,
                            const std::vector<std::vector<int>>& previous_routes,
                            const ReplanRequest& request) {
  std::vector<char> keep(static_cast<std::size_t>(previous.num_nodes), 1);
  for (const auto& v : previous.vehicles) {
    keep[v.start] = 0;
    keep[v.end] = 0;
  }
  for (int i : request.completed) keep[i] = 0;
  for (int i : request.skipped) keep[i] = 0;
  if (request.exclude_other_vehicles_tasks) {
    for (int v = 0; v < static_cast<int>(previous_routes.size()); ++v) {
      if (v == request.vehicle) continue;
      for (int i : previous_routes[v]) keep[i] = 0;
    }
  }
  if (request.location_node >= 0) keep[request.location_node] = 0;
  return keep;
}

// The reduced problem's nodes as previous indices: the location (kLocation when new), the end
// unless the vehicle stands on it, then the kept tasks.
std::vector<int> ReducedNodes(const std::vector<char>& keep, const ReplanRequest& request, int end,
                              bool at_end) {
  std::vector<int> to;
  to.push_back(request.location_node < 0 ? ReplanProblem::kLocation : request.location_node);
  if (!at_end) to.push_back(end);
  for (int i = 0; i < static_cast<int>(keep.size()); ++i) {
    if (keep[i]) to.push_back(i);
  }
  return to;
}

// Costs and rewards of the reduced problem. Legs into a new location are never used since it is
// only a start; they mirror the outgoing ones to keep the matrix valid.
void ReducedCosts(const Problem& previous, const ReplanRequest& request, const std::vector<int>& to,
                  bool at_end, Problem* p) {
  const int m = static_cast<int>(to.size());
  p->num_nodes = m;
  p->cost.assign(static_cast<std::size_t>(m) * m, 0.0);
  p->rewards.assign(static_cast<std::size_t>(m), 0.0);
  auto leg = [&](int a, int b) {
    if (a == ReplanProblem::kLocation) return request.location_cost[b];
    if (b == ReplanProblem::kLocation) return request.location_cost[a];
    return previous.Cost(a, b);
  };
  for (int a = 0; a < m; ++a) {
    if (to[a] >= 0 && a > 0 && (at_end || a > 1)) p->rewards[a] = previous.rewards[to[a]];
    for (int b = 0; b < m; ++b) {
      if (a != b) p->cost[static_cast<std::size_t>(a) * m + b] = leg(to[a], to[b]);
    }
  }
}

// Budget: what the plan expected minus what was used (paper), or battery minus reserve; >= 0.
double ReplanBudgetOf(const Problem& previous, const std::vector<int>& route,
                      const ReplanRequest& request) {
  const ScenarioMatrix* sc = previous.scenarios.get();
  double budget = 0.0;
  if (request.budget_mode == ReplanBudget::kPlanMeanMinusConsumed) {
    double plan_mean = 0.0;
    for (std::size_t k = 1; k < route.size(); ++k) {
      plan_mean +=
          sc != nullptr ? sc->Mean(route[k - 1], route[k]) : previous.Cost(route[k - 1], route[k]);
    }
    budget = plan_mean - request.energy_consumed;
  } else {
    budget = request.battery_capacity - request.energy_consumed - request.reserve;
  }
  return std::max(0.0, budget);
}

// The reduced scenario matrix's storage: samples [a][b][s] with given moments.
struct ReducedSamples {
  std::vector<float> samples;
  std::vector<double> mean, sd;
};

// Leg a -> b of the reduced matrix where one end is the new location and `j` the previous node
// at the other end: the request's samples when given, else the cost taken as certain.
void LocationLeg(const ReplanRequest& request, int ns, bool have_samples, int j, std::size_t ab,
                 ReducedSamples* out) {
  float* dst = out->samples.data() + ab * ns;
  if (have_samples) {
    const float* src = request.location_samples.data() + static_cast<std::size_t>(j) * ns;
    std::copy(src, src + ns, dst);
    double s = 0.0, ss = 0.0;
    for (int k = 0; k < ns; ++k) s += src[k];
    const double mu = s / ns;
    for (int k = 0; k < ns; ++k) ss += (src[k] - mu) * (src[k] - mu);
    out->mean[ab] = mu;
    out->sd[ab] = ns > 1 ? std::sqrt(ss / (ns - 1)) : 0.0;
  } else {
    std::fill(dst, dst + ns, static_cast<float>(request.location_cost[j]));
    out->mean[ab] = request.location_cost[j];
  }
}

// The previous scenario matrix reduced to the nodes `to` (legs from a new location from the
// request's samples, else certain).
std::shared_ptr<ScenarioMatrix> ReducedScenarios(const ScenarioMatrix& sc, int previous_nodes,
                                                 const ReplanRequest& request,
                                                 const std::vector<int>& to) {
  const int m = static_cast<int>(to.size());
  const int ns = sc.num_scenarios();
  const bool new_location = request.location_node < 0;
  const bool have_samples = new_location && request.location_samples.size() ==
                                                static_cast<std::size_t>(previous_nodes) * ns;
  if (new_location && !request.location_samples.empty() && !have_samples) {
    Fail("location_samples: expected num_nodes * num_scenarios floats");
  }
  ReducedSamples r;
  r.samples.assign(static_cast<std::size_t>(m) * m * ns, 0.0f);
  r.mean.assign(static_cast<std::size_t>(m) * m, 0.0);
  r.sd.assign(r.mean.size(), 0.0);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      if (a == b) continue;
      const std::size_t ab = static_cast<std::size_t>(a) * m + b;
      const int oa = to[a], ob = to[b];
      if (oa >= 0 && ob >= 0) {
        std::copy(sc.Leg(oa, ob), sc.Leg(oa, ob) + ns, r.samples.data() + ab * ns);
        r.mean[ab] = sc.Mean(oa, ob);
        r.sd[ab] = sc.StdDev(oa, ob);
      } else {
        LocationLeg(request, ns, have_samples, oa >= 0 ? oa : ob, ab, &r);
      }
    }
  }
  auto reduced = std::make_shared<ScenarioMatrix>(m, ns, std::move(r.samples));
  reduced->SetMoments(std::move(r.mean), std::move(r.sd));
  return reduced;
}

// Warm start: the remaining planned tasks, in the planned order, as reduced indices.
std::vector<int> WarmStart(const std::vector<int>& route, const std::vector<int>& to, int n,
                           bool at_end) {
  std::vector<int> reduced_of(static_cast<std::size_t>(n), -1);
  for (int a = 0; a < static_cast<int>(to.size()); ++a) {
    if (to[a] >= 0 && (a >= 2 || (at_end && a >= 1))) reduced_of[to[a]] = a;
  }
  std::vector<int> warm;
  for (std::size_t k = 1; k + 1 < route.size(); ++k) {
    if (reduced_of[route[k]] >= 0) warm.push_back(reduced_of[route[k]]);
  }
  return warm;
}

}  // namespace

ReplanProblem BuildReplanProblem(const Problem& previous,
                                 const std::vector<std::vector<int>>& previous_routes,
                                 const ReplanRequest& request) {
  CheckReplanInputs(previous, previous_routes, request);
  const auto& spec = previous.vehicles[static_cast<std::size_t>(request.vehicle)];
  const auto& route = previous_routes[static_cast<std::size_t>(request.vehicle)];
  const bool at_end = request.location_node >= 0 && request.location_node == spec.end;

  ReplanProblem out;
  out.to_original =
      ReducedNodes(KeptTasks(previous, previous_routes, request), request, spec.end, at_end);
  Problem& p = out.problem;
  ReducedCosts(previous, request, out.to_original, at_end, &p);
  out.budget = ReplanBudgetOf(previous, route, request);
  VehicleSpec vs;
  vs.budget = out.budget;
  vs.start = 0;
  vs.end = at_end ? 0 : 1;
  p.vehicles.push_back(vs);
  if (previous.scenarios != nullptr) {
    p.scenarios =
        ReducedScenarios(*previous.scenarios, previous.num_nodes, request, out.to_original);
  }
  out.warm_start = WarmStart(route, out.to_original, previous.num_nodes, at_end);
  return out;
}

ReplanResult Replan(const Problem& previous, const std::vector<std::vector<int>>& previous_routes,
                    const ReplanRequest& request, SolverOptions options) {
  ReplanResult out;
  out.reduced = BuildReplanProblem(previous, previous_routes, request);
  options.initial_routes = {out.reduced.warm_start};
  // A replan must be a small fraction of the initial planning time: it starts from the old
  // plan, so a short stagnation window suffices unless the caller chose one.
  if (options.stagnation_iterations == 0) {
    options.stagnation_iterations = std::max<std::int64_t>(
        kMinReplanStagnation, kReplanStagnationPerNode * out.reduced.problem.num_nodes);
  }
  out.result = Solve(out.reduced.problem, options);
  for (int a : out.result.routes.front().nodes)
    out.route_original.push_back(out.reduced.to_original[a]);
  return out;
}

}  // namespace waverley::solver
