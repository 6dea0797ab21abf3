#include "exchange.hpp"

#include "../objective.hpp"

namespace waverley::solver::internal {
namespace {

// An exchange may lose this much reward (relative) and still count as "equal reward": the
// rewards of x and u compared with rounding room.
constexpr double kGainRelTol = 1e-12;

// Order-dependent hash of the route versions: changes whenever any route changes.
std::uint64_t Signature(const Tour& t) {
  std::uint64_t h = 0;
  for (const auto& r : t.routes) h = h * 0x9E3779B97F4A7C15ULL + r.version;
  return h;
}

}  // namespace

ExchangeMove::ExchangeMove(const Model& model)
    : model_(model), clean_(static_cast<std::size_t>(model.num_vehicles()), {0, 0}) {}

void ExchangeMove::PriceInsertions(const Tour& t, int v, const std::vector<int>& unvisited) {
  const int k = static_cast<int>(t.routes[v].nodes.size());
  edges_.assign(unvisited.size(), CheapestEdges{});
  for (std::size_t a = 0; a < unvisited.size(); ++a) {
    const int u = unvisited[a];
    if (u < 0) continue;
    for (int e = 0; e <= k; ++e) {
      const int p = t.NodeAt(model_, v, e);
      const int q = t.NodeAt(model_, v, e + 1);
      edges_[a].Offer(model_.Cost(p, u) + model_.Cost(u, q) - model_.Cost(p, q), e);
    }
  }
}

std::optional<ExchangeMove::Candidate> ExchangeMove::Best(const Tour& t, int v,
                                                          const std::vector<int>& unvisited) const {
  const auto& r = t.routes[v];
  const int k = static_cast<int>(r.nodes.size());
  const double limit = model_.vehicle(v).limit;
  Candidate best;
  best.cost = r.cost;
  for (int i = 1; i <= k; ++i) {
    const int prev = t.NodeAt(model_, v, i - 1);
    const int x = t.NodeAt(model_, v, i);
    const int next = t.NodeAt(model_, v, i + 1);
    const double without =
        r.cost - model_.Cost(prev, x) - model_.Cost(x, next) + model_.Cost(prev, next);
    const double rx = model_.Reward(x);
    for (std::size_t a = 0; a < unvisited.size(); ++a) {
      const int u = unvisited[a];
      if (u < 0) continue;
      const double gain = model_.Reward(u) - rx;
      if (gain < -kGainRelTol * (1.0 + rx)) continue;
      const double gap = model_.Cost(prev, u) + model_.Cost(u, next) - model_.Cost(prev, next);
      const Placement at = PlaceAfterRemoval(edges_[a], i, gap);
      const double cost = without + at.delta;
      if (cost > limit) continue;
      if (!BetterRewardThenCost(gain, cost, best.gain, best.cost, MoveSlack(best.cost))) continue;
      if (model_.has_risk() && !RiskOk(t, v, i, at, u)) continue;
      best = {gain, cost, i, a, at};
    }
  }
  if (best.position < 0) return std::nullopt;
  return best;
}

bool ExchangeMove::RiskOk(const Tour& t, int v, int position, const Placement& at, int u) const {
  return model_.RiskOk(v, Exchanged(t.routes[v].nodes, position, at, u));
}

std::vector<int> ExchangeMove::Exchanged(const std::vector<int>& nodes, int position,
                                         const Placement& at, int u) {
  std::vector<int> out = nodes;
  ReplaceWith(&out, position, at, u);
  return out;
}

bool ExchangeMove::Run(Tour* t, std::vector<int>* unvisited, const Deadline& deadline) {
  if (unvisited->empty()) return false;
  bool changed = false;
  for (int v = 0; v < model_.num_vehicles() && !deadline.Expired(); ++v) {
    if (!model_.vehicle(v).usable) continue;
    const auto& r = t->routes[v];
    if (r.nodes.empty()) continue;
    const std::pair<std::uint64_t, std::uint64_t> key{r.version, Signature(*t)};
    if (clean_[v] == key) continue;
    PriceInsertions(*t, v, *unvisited);
    const std::optional<Candidate> best = Best(*t, v, *unvisited);
    if (!best) {
      clean_[v] = key;
      continue;
    }
    const int u = (*unvisited)[best->incoming];
    t->SetRoute(model_, v, Exchanged(r.nodes, best->position, best->at, u));
    (*unvisited)[best->incoming] = -1;
    changed = true;
  }
  return changed;
}

}  // namespace waverley::solver::internal
