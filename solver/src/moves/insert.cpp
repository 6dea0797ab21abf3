#include "insert.hpp"

#include <algorithm>

namespace waverley::solver::internal {
namespace {

// The added cost a score divides by is at least this share of the vehicle's budget, so that a
// free insertion (a customer on the way) gets a large finite score instead of a division by 0.
constexpr double kMinAddedCostRel = 1e-9;

}  // namespace

Slot CheapestSlot(const Model& model, const Tour& t, int v, int u) {
  Slot best;
  if (!model.vehicle(v).usable) return best;
  best.delta = kInf;
  const auto& nodes = t.routes[v].nodes;
  const int k = static_cast<int>(nodes.size());
  int a = model.vehicle(v).start;
  for (int e = 0; e <= k; ++e) {
    const int b = e < k ? nodes[e] : model.vehicle(v).end;
    const double d = model.Detour(a, u, b);
    if (d < best.delta) {
      best.delta = d;
      best.edge = e;
    }
    a = b;
  }
  return best;
}

void InsertMove::Refresh(const Tour& t, int v) {
  for (int k = 0; k < static_cast<int>(waiting_.size()); ++k) {
    if (waiting_[k] < 0) continue;
    const Slot s = CheapestSlot(model_, t, v, waiting_[k]);
    slot_delta_[Index(k, v)] = s.edge >= 0 ? s.delta : kInf;
    slot_edge_[Index(k, v)] = s.edge;
  }
}

InsertMove::Choice InsertMove::Pick(const Tour& t, core::Rng* rng, double noise) {
  double best_score = -1.0;
  Choice best;
  for (int k = 0; k < static_cast<int>(waiting_.size()); ++k) {
    const int u = waiting_[k];
    if (u < 0) continue;
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      const double d = Delta(k, v);
      if (d == kInf || t.routes[v].cost + d > model_.vehicle(v).limit) continue;
      double score =
          model_.Reward(u) / std::max(d, kMinAddedCostRel * (1.0 + model_.vehicle(v).budget));
      if (rng != nullptr && noise > 0.0) {
        // noise >= 1: scores are random (a random insertion order); below, a +-noise jitter.
        score = noise >= 1.0 ? rng->uniform_closed_open()
                             : score * (1.0 + noise * (2.0 * rng->uniform_closed_open() - 1.0));
      }
      if (score > best_score) {
        best_score = score;
        best = {k, v};
      }
    }
  }
  return best;
}

bool InsertMove::Commit(Tour* t, const Choice& c) {
  candidate_ = t->routes[c.v].nodes;
  candidate_.insert(candidate_.begin() + slot_edge_[Index(c.waiting, c.v)], waiting_[c.waiting]);
  if (model_.has_risk() && !model_.Feasible(c.v, candidate_, model_.RouteCost(c.v, candidate_))) {
    Delta(c.waiting, c.v) = kInf;  // not this route until it changes
    return false;
  }
  t->SetRoute(model_, c.v, std::move(candidate_));
  waiting_[c.waiting] = -1;
  return true;
}

bool InsertMove::Run(Tour* t, core::Rng* rng, double noise, const std::vector<char>* blocked,
                     const Deadline& deadline) {
  t->Unvisited(model_, &waiting_);
  if (blocked != nullptr) {
    std::erase_if(waiting_, [blocked](int i) { return (*blocked)[i] != 0; });
  }
  const int m = model_.num_vehicles();
  if (waiting_.empty()) return false;
  slot_delta_.assign(waiting_.size() * static_cast<std::size_t>(m), kInf);
  slot_edge_.assign(waiting_.size() * static_cast<std::size_t>(m), -1);
  for (int v = 0; v < m; ++v) Refresh(*t, v);
  bool inserted = false;
  while (!deadline.Expired()) {
    const Choice c = Pick(*t, rng, noise);
    if (c.waiting < 0) break;
    if (!Commit(t, c)) continue;
    inserted = true;
    Refresh(*t, c.v);
  }
  return inserted;
}

}  // namespace waverley::solver::internal
