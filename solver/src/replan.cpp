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

ReplanProblem BuildReplanProblem(const Problem& previous,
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
  const auto& spec = previous.vehicles[static_cast<size_t>(request.vehicle)];
  const auto& route = previous_routes[static_cast<size_t>(request.vehicle)];
  const ScenarioMatrix* sc = previous.scenarios.get();

  // Which previous nodes stay as tasks.
  std::vector<char> keep(static_cast<size_t>(n), 1);
  for (const auto& v : previous.vehicles) {
    keep[v.start] = 0;
    keep[v.end] = 0;
  }
  for (int i : request.completed) keep[i] = 0;
  for (int i : request.skipped) keep[i] = 0;
  if (request.exclude_other_vehicles_tasks) {
    for (int v = 0; v < nv; ++v) {
      if (v == request.vehicle) continue;
      for (int i : previous_routes[v]) keep[i] = 0;
    }
  }
  if (request.location_node >= 0) keep[request.location_node] = 0;

  ReplanProblem out;
  auto& to = out.to_original;
  const bool new_location = request.location_node < 0;
  const int end = spec.end;
  to.push_back(new_location ? ReplanProblem::kLocation : request.location_node);
  const bool at_end = !new_location && request.location_node == end;
  if (!at_end) to.push_back(end);
  for (int i = 0; i < n; ++i) {
    if (keep[i]) to.push_back(i);
  }
  const int m = static_cast<int>(to.size());
  Problem& p = out.problem;
  p.num_nodes = m;
  p.cost.assign(static_cast<size_t>(m) * m, 0.0);
  p.rewards.assign(static_cast<size_t>(m), 0.0);
  // Cost of a previous leg, with the new location as a node of its own (legs into it are never
  // used since it is only a start; they mirror the outgoing ones to keep the matrix valid).
  auto leg = [&](int a, int b) {
    if (a == ReplanProblem::kLocation) return request.location_cost[b];
    if (b == ReplanProblem::kLocation) return request.location_cost[a];
    return previous.Cost(a, b);
  };
  for (int a = 0; a < m; ++a) {
    if (to[a] >= 0 && a > 0 && (at_end || a > 1)) p.rewards[a] = previous.rewards[to[a]];
    for (int b = 0; b < m; ++b) {
      if (a != b) p.cost[static_cast<size_t>(a) * m + b] = leg(to[a], to[b]);
    }
  }
  // Budget: what the plan expected minus what was used (paper), or battery minus reserve.
  double budget = 0.0;
  if (request.budget_mode == ReplanBudget::kPlanMeanMinusConsumed) {
    double plan_mean = 0.0;
    for (size_t k = 1; k < route.size(); ++k) {
      plan_mean +=
          sc != nullptr ? sc->Mean(route[k - 1], route[k]) : previous.Cost(route[k - 1], route[k]);
    }
    budget = plan_mean - request.energy_consumed;
  } else {
    budget = request.battery_capacity - request.energy_consumed - request.reserve;
  }
  out.budget = std::max(0.0, budget);
  VehicleSpec vs;
  vs.budget = out.budget;
  vs.start = 0;
  vs.end = at_end ? 0 : 1;
  p.vehicles.push_back(vs);

  if (sc != nullptr) {
    const int ns = sc->num_scenarios();
    const bool have_samples =
        new_location && request.location_samples.size() == static_cast<size_t>(n) * ns;
    if (new_location && !request.location_samples.empty() && !have_samples) {
      Fail("location_samples: expected num_nodes * num_scenarios floats");
    }
    std::vector<float> samples(static_cast<size_t>(m) * m * ns, 0.0f);
    std::vector<double> mean(static_cast<size_t>(m) * m, 0.0), sd(mean.size(), 0.0);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        if (a == b) continue;
        const size_t ab = static_cast<size_t>(a) * m + b;
        float* dst = samples.data() + ab * ns;
        const int oa = to[a], ob = to[b];
        if (oa >= 0 && ob >= 0) {
          std::copy(sc->Leg(oa, ob), sc->Leg(oa, ob) + ns, dst);
          mean[ab] = sc->Mean(oa, ob);
          sd[ab] = sc->StdDev(oa, ob);
        } else {
          const int j = oa >= 0 ? oa : ob;  // the previous node at the other end
          if (have_samples) {
            const float* src = request.location_samples.data() + static_cast<size_t>(j) * ns;
            std::copy(src, src + ns, dst);
            double s = 0.0, ss = 0.0;
            for (int k = 0; k < ns; ++k) s += src[k];
            const double mu = s / ns;
            for (int k = 0; k < ns; ++k) ss += (src[k] - mu) * (src[k] - mu);
            mean[ab] = mu;
            sd[ab] = ns > 1 ? std::sqrt(ss / (ns - 1)) : 0.0;
          } else {
            std::fill(dst, dst + ns, static_cast<float>(request.location_cost[j]));
            mean[ab] = request.location_cost[j];
          }
        }
      }
    }
    auto reduced = std::make_shared<ScenarioMatrix>(m, ns, std::move(samples));
    reduced->SetMoments(std::move(mean), std::move(sd));
    p.scenarios = std::move(reduced);
  }
  // Warm start: the remaining planned tasks, in the planned order.
  std::vector<int> reduced_of(static_cast<size_t>(n), -1);
  for (int a = 0; a < m; ++a) {
    if (to[a] >= 0 && (a >= 2 || (at_end && a >= 1))) reduced_of[to[a]] = a;
  }
  for (size_t k = 1; k + 1 < route.size(); ++k) {
    if (reduced_of[route[k]] >= 0) out.warm_start.push_back(reduced_of[route[k]]);
  }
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
    options.stagnation_iterations =
        std::max<std::int64_t>(100, 10 * static_cast<std::int64_t>(out.reduced.problem.num_nodes));
  }
  out.result = Solve(out.reduced.problem, options);
  for (int a : out.result.routes.front().nodes)
    out.route_original.push_back(out.reduced.to_original[a]);
  return out;
}

}  // namespace waverley::solver
