#include "insert_reorder.hpp"

#include <algorithm>

#include "../route_order.hpp"
#include "insert.hpp"

namespace waverley::solver::internal {
namespace {

// Only overshoots up to this share of the vehicle's budget are tried: 2-opt / or-opt rarely win
// back more, and each attempt costs a full re-ordering.
constexpr double kMaxOvershootRel = 0.05;
// At most this many re-orderings per call: the descent calls the move again after any other
// move succeeds, so a few attempts per call find what there is to find.
constexpr int kMaxAttempts = 8;

}  // namespace

bool InsertReorderMove::Run(Tour* t, const Deadline& deadline) {
  t->Unvisited(model_, &unvisited_);
  std::stable_sort(unvisited_.begin(), unvisited_.end(),
                   [this](int a, int b) { return model_.Reward(a) > model_.Reward(b); });
  int attempts = 0;
  for (int u : unvisited_) {
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      const auto& mv = model_.vehicle(v);
      // Gain and validity: the cheapest slot, overshooting the budget by a little.
      const Slot s = CheapestSlot(model_, *t, v, u);
      if (s.edge < 0) continue;
      const double over = t->routes[v].cost + s.delta - mv.limit;
      if (over <= 0.0 || over > kMaxOvershootRel * mv.budget) continue;
      if (++attempts > kMaxAttempts || deadline.Expired()) return false;
      std::vector<int> nodes = t->routes[v].nodes;
      nodes.insert(nodes.begin() + s.edge, u);
      double cost = t->routes[v].cost + s.delta;
      ImproveRouteOrder(model_, v, &nodes, &cost);
      // Apply when the re-ordered route fits.
      if (cost <= mv.limit && model_.RiskOk(v, nodes)) {
        t->SetRoute(model_, v, std::move(nodes));
        return true;
      }
    }
  }
  return false;
}

}  // namespace waverley::solver::internal
