// The worker's ruin step: removal operators, drawn at random, then the hand-over of two routes.
#include <algorithm>
#include <cmath>

#include "worker.hpp"

namespace waverley::solver::internal {
namespace {

// Removal operators and their weights out of kOperatorDraws: random 3, segment 2, related 2,
// worst 2, whole route 1, and 1 for a random removal followed by the hand-over of two routes.
// Random removal is the most common because it is the least biased.
constexpr int kOperatorDraws = 11;
constexpr int kRandomEnd = 3;      // draws [0, 3): random
constexpr int kSegmentEnd = 5;     // [3, 5): a segment of one route
constexpr int kRelatedEnd = 7;     // [5, 7): related
constexpr int kWorstEnd = 9;       // [7, 9): worst; [9, 10): whole route
constexpr int kHandOverDraw = 10;  // 10: random removal, then the hand-over
// The fewest customers a removal may take out at most, however small the tour.
constexpr int kMinRemovalCap = 2;
// Worst removal ranks customers by reward per saved cost; the saving is floored here so that a
// customer on the way (saving 0) ranks last instead of dividing by zero.
constexpr double kMinSaving = 1e-9;
// Worst removal picks rank floor(u^3 * n) (WorstRank): cubing the uniform biases the picks
// strongly toward the worst ranks while leaving every customer a chance.
double WorstRank(double u) { return u * u * u; }

}  // namespace

void Worker::Destroy(Tour* t) {
  removed_.assign(static_cast<size_t>(model_.num_nodes()), 0);
  visited_.clear();
  for (const auto& r : t->routes) visited_.insert(visited_.end(), r.nodes.begin(), r.nodes.end());
  const int nv = static_cast<int>(visited_.size());
  if (nv == 0) return;
  const int max_q =
      std::max(kMinRemovalCap, static_cast<int>(std::ceil(params_.max_remove_fraction * nv)));
  const int q = std::min(nv, 1 + rng_.below(max_q));
  int op = rng_.below(kOperatorDraws);
  const bool hand_over = op == kHandOverDraw;
  if (hand_over) op = rng_.below(kRandomEnd);  // a random removal first, then the hand-over
  if (op < kRandomEnd) {
    RemoveRandom(q);
  } else if (op < kSegmentEnd) {
    RemoveSegment(*t, q);
  } else if (op < kRelatedEnd) {
    RemoveRelated(q);
  } else if (op < kWorstEnd) {
    RemoveWorst(*t, q);
  } else {
    RemoveRoute(*t);
  }
  DropRemoved(t);
  if (hand_over) HandOverRoutes(t);
}

void Worker::RemoveRandom(int q) {
  const int nv = static_cast<int>(visited_.size());
  for (int k = 0; k < q; ++k) {
    const int pick = k + rng_.below(nv - k);
    std::swap(visited_[k], visited_[pick]);
    removed_[visited_[k]] = 1;
  }
}

int Worker::RandomNonEmptyRoute(const Tour& t) {
  std::vector<int> nonempty;
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    if (!t.routes[v].nodes.empty()) nonempty.push_back(v);
  }
  return nonempty[rng_.below(static_cast<int>(nonempty.size()))];
}

void Worker::RemoveSegment(const Tour& t, int q) {
  const auto& nodes = t.routes[RandomNonEmptyRoute(t)].nodes;
  const int k = static_cast<int>(nodes.size());
  const int len = std::min(k, q);
  const int from = rng_.below(k - len + 1);
  for (int p = from; p < from + len; ++p) removed_[nodes[p]] = 1;
}

void Worker::RemoveRelated(int q) {
  // The nearest visited customers (by c(i, j) + c(j, i)) of a random one, itself included.
  const int seed = visited_[rng_.below(static_cast<int>(visited_.size()))];
  std::vector<std::pair<double, int>> near;
  near.reserve(visited_.size());
  for (int i : visited_) near.emplace_back(model_.Cost(seed, i) + model_.Cost(i, seed), i);
  std::partial_sort(near.begin(), near.begin() + q, near.end());
  for (int k = 0; k < q; ++k) removed_[near[k].second] = 1;
}

void Worker::RemoveWorst(const Tour& t, int q) {
  // Little reward for the cost they cause, at a randomised rank.
  std::vector<std::pair<double, int>> ratio;
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    const auto& nodes = t.routes[v].nodes;
    const int k = static_cast<int>(nodes.size());
    int prev = model_.vehicle(v).start;
    for (int p = 0; p < k; ++p) {
      const int next = p + 1 < k ? nodes[p + 1] : model_.vehicle(v).end;
      const double saving = model_.Detour(prev, nodes[p], next);
      ratio.emplace_back(model_.Reward(nodes[p]) / std::max(saving, kMinSaving), nodes[p]);
      prev = nodes[p];
    }
  }
  std::sort(ratio.begin(), ratio.end());
  for (int k = 0; k < q; ++k) {
    const double u = rng_.uniform_closed_open();
    int pick = static_cast<int>(WorstRank(u) * static_cast<double>(ratio.size()));
    while (removed_[ratio[pick].second]) pick = (pick + 1) % static_cast<int>(ratio.size());
    removed_[ratio[pick].second] = 1;
  }
}

void Worker::RemoveRoute(const Tour& t) {
  for (int i : t.routes[RandomNonEmptyRoute(t)].nodes) removed_[i] = 1;
}

void Worker::DropRemoved(Tour* t) {
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    const auto& nodes = t->routes[v].nodes;
    std::vector<int> kept;
    for (int i : nodes) {
      if (!removed_[i]) kept.push_back(i);
    }
    if (kept.size() == nodes.size()) continue;
    // Without the triangle inequality (or under a scenario constraint) a removal can make a
    // route worse; such a route keeps its nodes.
    if (!model_.Feasible(v, kept, model_.RouteCost(v, kept))) {
      for (int i : nodes) removed_[i] = 0;
      continue;
    }
    t->SetRoute(model_, v, std::move(kept));
  }
}

void Worker::HandOverRoutes(Tour* t) {
  // Vehicles with different budgets: hand one route's customers to another vehicle (same start
  // and end) and its to the first, when both fit. Neutral for the objective, so the descent
  // never makes this move itself; the insertions after it may profit.
  const int m = model_.num_vehicles();
  const int a = rng_.below(m), b = rng_.below(m);
  const auto& va = model_.vehicle(a);
  const auto& vb = model_.vehicle(b);
  if (a != b && va.usable && vb.usable && va.start == vb.start && va.end == vb.end &&
      t->routes[a].cost <= vb.limit && t->routes[b].cost <= va.limit) {
    std::vector<int> na = t->routes[a].nodes, nb = t->routes[b].nodes;
    if (model_.RiskOk(a, nb) && model_.RiskOk(b, na)) {
      t->SetRoute(model_, a, std::move(nb));
      t->SetRoute(model_, b, std::move(na));
    }
  }
}

}  // namespace waverley::solver::internal
