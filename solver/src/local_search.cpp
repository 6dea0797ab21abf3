#include "local_search.hpp"

#include "route_order.hpp"

namespace waverley::solver::internal {
namespace {

// Each pass strictly improves (reward, -cost), so the descent ends on its own; the cap only
// guards against a loop on rounding noise.
constexpr int kMaxPasses = 10000;

}  // namespace

LocalSearch::LocalSearch(const Model& model, const Deadline& deadline)
    : model_(model),
      deadline_(deadline),
      insert_(model),
      exchange_(model),
      inter_route_(model),
      insert_reorder_(model),
      order_clean_(static_cast<std::size_t>(model.num_vehicles()), 0) {}

bool LocalSearch::ImproveOrders(Tour* t) {
  bool changed = false;
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    auto& r = t->routes[v];
    if (!model_.vehicle(v).usable || r.nodes.size() < 2 || order_clean_[v] == r.version) continue;
    std::vector<int> nodes = r.nodes;
    double cost = r.cost;
    if (ImproveRouteOrder(model_, v, &nodes, &cost) && cost < r.cost) {
      t->SetRoute(model_, v, std::move(nodes));
      changed = true;
    }
    order_clean_[v] = r.version;
  }
  if (changed) t->Recount();
  return changed;
}

void LocalSearch::Optimize(Tour* t) {
  for (int pass = 0; pass < kMaxPasses && !deadline_.Expired(); ++pass) {
    bool improved = ImproveOrders(t);
    improved |= Insert(t, nullptr, 0.0, nullptr);
    t->Unvisited(model_, &unvisited_);
    improved |= exchange_.Run(t, &unvisited_, deadline_);
    improved |= inter_route_.Run(t, deadline_);
    if (!improved) improved = insert_reorder_.Run(t, deadline_);
    if (!improved) break;
  }
}

}  // namespace waverley::solver::internal
