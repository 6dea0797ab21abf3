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

}  // namespace

Tour ExactTour(const Model& model) {
  const auto& cust = model.customers();
  const int k = static_cast<int>(cust.size());
  if (k > 20) throw std::invalid_argument("exact solver: too many customers");
  const size_t full = size_t{1} << k;
  const int m = model.num_vehicles();
  std::vector<double> reward(full, 0.0);
  for (size_t s = 1; s < full; ++s) {
    const int low = __builtin_ctzll(s);
    reward[s] = reward[s & (s - 1)] + model.Reward(cust[low]);
  }
  // Per vehicle: cheapest cost of exactly each subset (kInf infeasible); identical vehicles share.
  std::map<std::tuple<int, int, double>, std::vector<double>> cache;
  std::vector<const std::vector<double>*> cost_of(m, nullptr);
  static const std::vector<double> kNone;
  for (int v = 0; v < m; ++v) {
    const auto& mv = model.vehicle(v);
    if (!mv.usable) continue;
    auto key = std::make_tuple(mv.start, mv.end, mv.limit);
    auto it = cache.find(key);
    if (it == cache.end()) {
      it = cache.emplace(key, HeldKarp(model, mv.start, mv.end, mv.limit, cust, nullptr)).first;
    }
    cost_of[v] = &it->second;
  }
  // value(T): best (reward, -cost) of vehicles 0..v on customers within T. Objective as a pair
  // compared lexicographically with the reward tolerance.
  struct Value {
    double reward = 0.0;
    double cost = 0.0;
  };
  auto better = [](const Value& a, const Value& b) {
    if (RewardGreater(a.reward, b.reward)) return true;
    if (RewardGreater(b.reward, a.reward)) return false;
    return a.cost < b.cost - 1e-12;
  };
  std::vector<Value> prev(full), cur(full);
  std::vector<std::vector<std::uint32_t>> choice(m, std::vector<std::uint32_t>());
  // Vehicle 0 via a subset-max sweep; the others by submask enumeration (3^k).
  for (int v = 0; v < m; ++v) {
    const bool last = v == m - 1;
    auto& ch = choice[v];
    ch.assign(full, 0);
    const std::vector<double>* costs = cost_of[v];
    if (v == 0) {
      for (size_t s = 0; s < full; ++s) {
        if (costs != nullptr && (*costs)[s] != kInf) {
          cur[s] = {reward[s], (*costs)[s]};
          ch[s] = static_cast<std::uint32_t>(s);
        } else {
          cur[s] = {0.0, costs != nullptr && (*costs)[0] != kInf ? (*costs)[0] : 0.0};
          ch[s] = 0;
        }
      }
      for (int b = 0; b < k; ++b) {
        for (size_t s = 0; s < full; ++s) {
          if (!(s & (size_t{1} << b))) continue;
          const size_t t = s ^ (size_t{1} << b);
          if (better(cur[t], cur[s])) {
            cur[s] = cur[t];
            ch[s] = ch[t];
          }
        }
      }
    } else {
      std::swap(prev, cur);
      const size_t from = last ? full - 1 : 0;
      for (size_t t = from; t < full; ++t) {
        const double empty_cost = costs != nullptr && (*costs)[0] != kInf ? (*costs)[0] : 0.0;
        Value best{prev[t].reward, prev[t].cost + empty_cost};
        std::uint32_t arg = 0;
        if (costs != nullptr) {
          for (size_t s = t; s != 0; s = (s - 1) & t) {
            const double c = (*costs)[s];
            if (c == kInf) continue;
            const Value& rest = prev[t & ~s];
            Value val{reward[s] + rest.reward, c + rest.cost};
            if (better(val, best)) {
              best = val;
              arg = static_cast<std::uint32_t>(s);
            }
          }
        }
        cur[t] = best;
        ch[t] = arg;
      }
    }
  }
  // Walk back from the full set.
  std::vector<size_t> subset(m, 0);
  size_t rest = full - 1;
  for (int v = m - 1; v >= 0; --v) {
    subset[v] = choice[v][rest];
    rest &= ~subset[v];
  }
  Tour t(model);
  for (int v = 0; v < m; ++v) {
    if (subset[v] == 0 || cost_of[v] == nullptr) continue;
    std::vector<int> nodes;
    for (int b = 0; b < k; ++b) {
      if (subset[v] & (size_t{1} << b)) nodes.push_back(cust[b]);
    }
    std::vector<int> order;
    const auto& mv = model.vehicle(v);
    HeldKarp(model, mv.start, mv.end, mv.limit, nodes, &order);
    t.SetRoute(model, v, std::move(order));
  }
  return t;
}

}  // namespace waverley::solver::internal
