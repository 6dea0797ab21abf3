#include "exact.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "waverley/solver/solver.hpp"

namespace waverley::solver::internal {
namespace {

// Held-Karp from `start` over subsets of `nodes`, ending at `end`. Returns, per subset, the
// cheapest cost of a route covering exactly it (kInf when above `limit`); with `order`, also
// the best order of the full set.
std::vector<double> HeldKarp(const Model& m, int start, int end, double limit,
                             const std::vector<int>& nodes, std::vector<int>* order) {
  const int k = static_cast<int>(nodes.size());
  const size_t full = size_t{1} << k;
  std::vector<double> dp(full * static_cast<size_t>(k), kInf);  // dp[S * k + j], j in S last
  for (int j = 0; j < k; ++j) {
    const double c = m.Cost(start, nodes[j]);
    if (c <= limit) dp[(size_t{1} << j) * k + j] = c;
  }
  std::vector<double> route(full, kInf);
  route[0] = m.Cost(start, end) <= limit ? m.Cost(start, end) : kInf;
  for (size_t s = 1; s < full; ++s) {
    double best = kInf;
    for (int j = 0; j < k; ++j) {
      const double here = dp[s * k + j];
      if (here == kInf) continue;
      best = std::min(best, here + m.Cost(nodes[j], end));
      // Costs are >= 0, so a prefix already over the limit cannot be extended.
      for (int l = 0; l < k; ++l) {
        if (s & (size_t{1} << l)) continue;
        const double c = here + m.Cost(nodes[j], nodes[l]);
        if (c > limit) continue;
        double& slot = dp[(s | (size_t{1} << l)) * k + l];
        if (c < slot) slot = c;
      }
    }
    route[s] = best <= limit ? best : kInf;
  }
  if (order != nullptr && k > 0) {
    order->clear();
    size_t s = full - 1;
    int last = -1;
    double target = route[s];
    for (int j = 0; j < k; ++j) {
      if (dp[s * k + j] != kInf && dp[s * k + j] + m.Cost(nodes[j], end) == target) {
        last = j;
        break;
      }
    }
    while (last >= 0) {
      order->push_back(nodes[last]);
      const double here = dp[s * k + last];
      const size_t prev = s & ~(size_t{1} << last);
      int found = -1;
      if (prev != 0) {
        for (int j = 0; j < k; ++j) {
          if (dp[prev * k + j] != kInf &&
              dp[prev * k + j] + m.Cost(nodes[j], nodes[last]) == here) {
            found = j;
            break;
          }
        }
      }
      s = prev;
      last = found;
    }
    std::reverse(order->begin(), order->end());
  }
  return route;
}

// The DP's value of a set of customers T: the best (reward, cost) of the vehicles so far on
// customers within T.
struct Value {
  double reward = 0.0;
  double cost = 0.0;
};

// Costs in the DP are sums over the same legs in the same order, so a tiny absolute slack
// suffices to keep exact ties (identical vehicles) from flipping.
constexpr double kExactCostTol = 1e-12;

bool Better(const Value& a, const Value& b) {
  return BetterRewardThenCost(a.reward, a.cost, b.reward, b.cost, kExactCostTol);
}

// Reward of every subset of `cust` (bit b: cust[b]).
std::vector<double> SubsetRewards(const Model& model, const std::vector<int>& cust) {
  const std::size_t full = std::size_t{1} << cust.size();
  std::vector<double> reward(full, 0.0);
  for (std::size_t s = 1; s < full; ++s) {
    const int low = __builtin_ctzll(s);
    reward[s] = reward[s & (s - 1)] + model.Reward(cust[low]);
  }
  return reward;
}

// Per vehicle: the cheapest cost of exactly each subset (kInf when infeasible), nullptr for an
// unusable vehicle. Vehicles with the same start, end and limit share one table in `cache`.
using CostCache = std::map<std::tuple<int, int, double>, std::vector<double>>;
std::vector<const std::vector<double>*> SubsetCosts(const Model& model,
                                                    const std::vector<int>& cust,
                                                    CostCache* cache) {
  std::vector<const std::vector<double>*> cost_of(model.num_vehicles(), nullptr);
  for (int v = 0; v < model.num_vehicles(); ++v) {
    const auto& mv = model.vehicle(v);
    if (!mv.usable) continue;
    auto key = std::make_tuple(mv.start, mv.end, mv.limit);
    auto it = cache->find(key);
    if (it == cache->end()) {
      it = cache->emplace(key, HeldKarp(model, mv.start, mv.end, mv.limit, cust, nullptr)).first;
    }
    cost_of[v] = &it->second;
  }
  return cost_of;
}

// Cost of the vehicle's empty route (0 for an unusable vehicle, which stays home).
double EmptyCost(const std::vector<double>* costs) {
  return costs != nullptr && (*costs)[0] != kInf ? (*costs)[0] : 0.0;
}

// The first vehicle: value(T) = best over subsets S of T of its route on exactly S, by a
// subset-max sweep over the bits (k 2^k instead of 3^k).
void FirstVehicle(const std::vector<double>* costs, const std::vector<double>& reward, int k,
                  std::vector<Value>* cur, std::vector<std::uint32_t>* choice) {
  const std::size_t full = reward.size();
  for (std::size_t s = 0; s < full; ++s) {
    if (costs != nullptr && (*costs)[s] != kInf) {
      (*cur)[s] = {reward[s], (*costs)[s]};
      (*choice)[s] = static_cast<std::uint32_t>(s);
    } else {
      (*cur)[s] = {0.0, EmptyCost(costs)};
      (*choice)[s] = 0;
    }
  }
  for (int b = 0; b < k; ++b) {
    for (std::size_t s = 0; s < full; ++s) {
      if (!(s & (std::size_t{1} << b))) continue;
      const std::size_t t = s ^ (std::size_t{1} << b);
      if (Better((*cur)[t], (*cur)[s])) {
        (*cur)[s] = (*cur)[t];
        (*choice)[s] = (*choice)[t];
      }
    }
  }
}

// A further vehicle: value(T) = best over submasks S of T of its route on S plus the previous
// vehicles' value on T \ S (3^k). The last vehicle needs T = all customers only.
void NextVehicle(const std::vector<double>* costs, const std::vector<double>& reward, bool last,
                 const std::vector<Value>& prev, std::vector<Value>* cur,
                 std::vector<std::uint32_t>* choice) {
  const std::size_t full = reward.size();
  for (std::size_t t = last ? full - 1 : 0; t < full; ++t) {
    Value best{prev[t].reward, prev[t].cost + EmptyCost(costs)};
    std::uint32_t arg = 0;
    if (costs != nullptr) {
      for (std::size_t s = t; s != 0; s = (s - 1) & t) {
        const double c = (*costs)[s];
        if (c == kInf) continue;
        const Value& rest = prev[t & ~s];
        const Value val{reward[s] + rest.reward, c + rest.cost};
        if (Better(val, best)) {
          best = val;
          arg = static_cast<std::uint32_t>(s);
        }
      }
    }
    (*cur)[t] = best;
    (*choice)[t] = arg;
  }
}

// Walks the choices back from the full set and orders each vehicle's subset by Held-Karp.
Tour BuildTour(const Model& model, const std::vector<int>& cust,
               const std::vector<std::vector<std::uint32_t>>& choice,
               const std::vector<const std::vector<double>*>& cost_of) {
  const int m = model.num_vehicles();
  const int k = static_cast<int>(cust.size());
  std::vector<std::size_t> subset(m, 0);
  std::size_t rest = (std::size_t{1} << k) - 1;
  for (int v = m - 1; v >= 0; --v) {
    subset[v] = choice[v][rest];
    rest &= ~subset[v];
  }
  Tour t(model);
  for (int v = 0; v < m; ++v) {
    if (subset[v] == 0 || cost_of[v] == nullptr) continue;
    std::vector<int> nodes;
    for (int b = 0; b < k; ++b) {
      if (subset[v] & (std::size_t{1} << b)) nodes.push_back(cust[b]);
    }
    std::vector<int> order;
    const auto& mv = model.vehicle(v);
    HeldKarp(model, mv.start, mv.end, mv.limit, nodes, &order);
    t.SetRoute(model, v, std::move(order));
  }
  return t;
}

}  // namespace

Tour ExactTour(const Model& model) {
  const auto& cust = model.customers();
  const int k = static_cast<int>(cust.size());
  if (k > kMaxExactCustomers) throw std::invalid_argument("exact solver: too many customers");
  const std::size_t full = std::size_t{1} << k;
  const int m = model.num_vehicles();
  const std::vector<double> reward = SubsetRewards(model, cust);
  CostCache cache;
  const auto cost_of = SubsetCosts(model, cust, &cache);
  std::vector<Value> prev(full), cur(full);
  std::vector<std::vector<std::uint32_t>> choice(m, std::vector<std::uint32_t>(full, 0));
  for (int v = 0; v < m; ++v) {
    if (v == 0) {
      FirstVehicle(cost_of[v], reward, k, &cur, &choice[v]);
    } else {
      std::swap(prev, cur);
      NextVehicle(cost_of[v], reward, v == m - 1, prev, &cur, &choice[v]);
    }
  }
  return BuildTour(model, cust, choice, cost_of);
}

}  // namespace waverley::solver::internal
