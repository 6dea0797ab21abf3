#include "tour.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace waverley::solver::internal {

std::uint64_t NextRouteVersion() {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

Tour::Tour(const Model& model) {
  routes.resize(model.num_vehicles());
  route_of.assign(model.num_nodes(), -1);
  for (int v = 0; v < model.num_vehicles(); ++v) {
    routes[v].cost = model.vehicle(v).usable ? model.RouteCost(v, {}) : 0.0;
    routes[v].version = NextRouteVersion();
  }
  Recount();
}

void Tour::SetRoute(const Model& model, int v, std::vector<int> nodes) {
  Route& r = routes[v];
  // Only nodes still marked as this route's: a swap may already have given one to another.
  for (int i : r.nodes) {
    if (route_of[i] == v) route_of[i] = -1;
  }
  r.nodes = std::move(nodes);
  r.reward = 0.0;
  for (int i : r.nodes) {
    route_of[i] = v;
    r.reward += model.Reward(i);
  }
  r.cost = model.vehicle(v).usable ? model.RouteCost(v, r.nodes) : 0.0;
  r.version = NextRouteVersion();
  Recount();
}

void Tour::Recount() {
  reward = 0.0;
  cost = 0.0;
  for (const auto& r : routes) {
    reward += r.reward;
    cost += r.cost;
  }
}

bool Tour::BetterThan(const Tour& other) const {
  return BetterRewardThenCost(reward, cost, other.reward, other.cost,
                              kTourCostRelTol * (1.0 + std::abs(other.cost)));
}

int Tour::NodeAt(const Model& model, int v, int p) const {
  const auto& nodes = routes[v].nodes;
  if (p == 0) return model.vehicle(v).start;
  if (p == static_cast<int>(nodes.size()) + 1) return model.vehicle(v).end;
  return nodes[p - 1];
}

void Tour::Unvisited(const Model& model, std::vector<int>* out) const {
  out->clear();
  for (int i : model.customers()) {
    if (route_of[i] < 0 && model.Reward(i) > 0.0) out->push_back(i);
  }
}

std::uint64_t Tour::Fingerprint() const {
  std::uint64_t h = 0;
  for (size_t i = 0; i < route_of.size(); ++i) {
    if (route_of[i] < 0) continue;
    std::uint64_t x = (static_cast<std::uint64_t>(i) << 8) ^ 0x9E3779B97F4A7C15ULL;
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 29;
    h += x;  // sum: independent of which route holds the node (identical vehicles are symmetric)
  }
  return h;
}

}  // namespace waverley::solver::internal
